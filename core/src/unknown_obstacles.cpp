#include "omnidwa/unknown_obstacles.hpp"
#include "omnidwa/config/reactive_settings.hpp"
#include "omnidwa/validation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>


namespace omnidwa {
namespace {

constexpr double kMaxOriginNorm_m = 1e9;  // keeps voxel keys far from int64 overflow

}  // namespace

std::vector<std::string> UnknownObstacleParams::validate() const {
  std::vector<std::string> p = config::range_problems(*this, "unknown_obstacles");
  if (std::isfinite(range_min_m) && std::isfinite(range_max_m) && range_max_m < range_min_m)
    p.push_back("unknown_obstacles.range_max_m must be >= range_min_m (" + format_number(range_min_m) + "), got " +
                format_number(range_max_m));
  return p;
}


UnknownObstacleMap::UnknownObstacleMap(UnknownObstacleParams params)
    : params_(params), problems_(params.validate()), query_(std::make_unique<KdTreeMap>(std::vector<Vec3>{})) {}

UnknownObstacleMap::~UnknownObstacleMap() = default;

void UnknownObstacleMap::clear() {
  if (!voxels_.empty()) {
    voxels_.clear();
    rebuild_query();
  }
}

void UnknownObstacleMap::rebuild_query() {
  std::vector<Vec3> pts;
  pts.reserve(voxels_.size());
  for (const auto& v : voxels_) pts.push_back(v.centroid_W);
  query_ = std::make_unique<KdTreeMap>(std::move(pts));
  ++revision_;
}

std::size_t UnknownObstacleMap::expire(double now_s) {
  if (!std::isfinite(now_s) || !problems_.empty() || params_.memory != ObstacleMemory::Ttl) return 0;
  const double ttl = params_.ttl_s;
  const auto end = std::remove_if(voxels_.begin(), voxels_.end(),
                                  [&](const Voxel& v) { return now_s - v.stamp_s >= ttl; });
  const std::size_t removed = static_cast<std::size_t>(voxels_.end() - end);
  voxels_.erase(end, voxels_.end());
  if (removed > 0) rebuild_query();
  return removed;
}

std::size_t UnknownObstacleMap::evict_over_capacity() {
  if (voxels_.size() <= params_.max_voxels) return 0;
  const std::size_t excess = voxels_.size() - params_.max_voxels;
  order_.resize(voxels_.size());
  std::iota(order_.begin(), order_.end(), std::size_t{0});
  // Oldest stamp first; ties by key (voxels_ is key-sorted, so by index).
  std::nth_element(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(excess - 1), order_.end(),
                   [&](std::size_t a, std::size_t b) {
                     if (voxels_[a].stamp_s != voxels_[b].stamp_s) return voxels_[a].stamp_s < voxels_[b].stamp_s;
                     return a < b;
                   });
  // Mark the first `excess` of that order with a NaN stamp and remove them.
  for (std::size_t i = 0; i < excess; ++i) voxels_[order_[i]].stamp_s = std::nan("");
  voxels_.erase(std::remove_if(voxels_.begin(), voxels_.end(), [](const Voxel& v) { return std::isnan(v.stamp_s); }),
                voxels_.end());
  return excess;
}

std::size_t UnknownObstacleMap::forget_outside(const Vec3& centre_W) {
  if (params_.memory != ObstacleMemory::Raycast || !problems_.empty() || !all_finite(centre_W)) return 0;
  const double h = params_.local_box_half_extent_m;
  const auto end = std::remove_if(voxels_.begin(), voxels_.end(), [&](const Voxel& v) {
    return !((v.centroid_W - centre_W).cwiseAbs().maxCoeff() <= h);
  });
  const std::size_t removed = static_cast<std::size_t>(voxels_.end() - end);
  voxels_.erase(end, voxels_.end());
  if (removed > 0) rebuild_query();
  return removed;
}

std::size_t UnknownObstacleMap::clear_seen_through(const DepthFrame& frame, double stamp_s) {
  if (params_.memory != ObstacleMemory::Raycast || !problems_.empty() || !std::isfinite(stamp_s) ||
      !frame.valid())
    return 0;
  const std::size_t removed = remove_seen_through(frame, stamp_s);
  if (removed > 0) rebuild_query();
  return removed;
}

std::size_t UnknownObstacleMap::remove_seen_through(const DepthFrame& frame, double stamp_s) {
  if (voxels_.empty()) return 0;
  const PinholeCamera& cam = frame.camera;
  pyramid_.build(frame);
  const Mat3 R_C_W = frame.T_W_C.q_W_B.normalized().toRotationMatrix().transpose();
  const Vec3 o_W = frame.T_W_C.p_W;
  const double s = params_.voxel_size_m;
  // Cube edges in C: the images of s times the world axes.
  const Vec3 ex = s * R_C_W.col(0), ey = s * R_C_W.col(1), ez = s * R_C_W.col(2);
  const double z_near_min = std::max(cam.min_range_m, 0.0);
  auto seen_through = [&](const Voxel& v) {
    if (stamp_s < v.stamp_s) return false;  // an older frame never clears a newer observation
    const Vec3 base_W(static_cast<double>(v.key.i) * s, static_cast<double>(v.key.j) * s,
                      static_cast<double>(v.key.k) * s);
    const Vec3 c0 = R_C_W * (base_W - o_W);
    double z_lo = INFINITY, z_hi = -INFINITY, u_lo = INFINITY, u_hi = -INFINITY, v_lo = INFINITY,
           v_hi = -INFINITY;
    Vec3 corner[8];
    for (int n = 0; n < 8; ++n) {
      corner[n] = c0 + ((n & 1) ? ex : Vec3::Zero()) + ((n & 2) ? ey : Vec3::Zero()) + ((n & 4) ? ez : Vec3::Zero());
      z_lo = std::min(z_lo, corner[n].z());
      z_hi = std::max(z_hi, corner[n].z());
    }
    if (!(z_lo >= z_near_min && z_lo > 0.0)) return false;  // too near (or behind): unobservable
    const double threshold = z_hi + params_.clear_margin_m + params_.clear_margin_per_m2 * z_hi * z_hi;
    if (!(threshold < cam.max_range_m)) return false;  // "nothing within max range" cannot prove it
    for (const Vec3& c : corner) {
      const double u = cam.u_of(c), w = cam.v_of(c);
      u_lo = std::min(u_lo, u), u_hi = std::max(u_hi, u);
      v_lo = std::min(v_lo, w), v_hi = std::max(v_hi, w);
    }
    if (!(u_hi - u_lo >= 1.0 && v_hi - v_lo >= 1.0)) return false;  // smaller than a pixel
    // Pixels covering the box by area; the whole box must lie inside the image.
    const double pu0 = std::floor(u_lo + 0.5), pu1 = std::floor(u_hi + 0.5);
    const double pv0 = std::floor(v_lo + 0.5), pv1 = std::floor(v_hi + 0.5);
    if (!(pu0 >= 0.0 && pv0 >= 0.0 && pu1 <= cam.width_px - 1 && pv1 <= cam.height_px - 1)) return false;
    return pyramid_.all_deeper_than(static_cast<int>(pu0), static_cast<int>(pv0), static_cast<int>(pu1),
                                    static_cast<int>(pv1), threshold);
  };
  const auto end = std::remove_if(voxels_.begin(), voxels_.end(), seen_through);
  const std::size_t removed = static_cast<std::size_t>(voxels_.end() - end);
  voxels_.erase(end, voxels_.end());
  return removed;
}

const UnknownIntegrateStats& UnknownObstacleMap::integrate(const DepthFrame& frame, double stamp_s,
                                                            const DistanceQuery* static_map) {
  if (params_.memory == ObstacleMemory::Ttl) return integrate(frame.points_W, frame.T_W_C.p_W, stamp_s, static_map);
  if (!frame.valid()) {
    stats_ = {};
    stats_.input_points = frame.points_W.size();
    stats_.status = IntegrateStatus::InvalidInput;
    return stats_;
  }
  return integrate_impl(frame.points_W, frame.T_W_C.p_W, stamp_s, static_map, &frame);
}

const UnknownIntegrateStats& UnknownObstacleMap::integrate(const std::vector<Vec3>& cloud_W,
                                                            const Vec3& sensor_origin_W, double stamp_s,
                                                            const DistanceQuery* static_map) {
  return integrate_impl(cloud_W, sensor_origin_W, stamp_s, static_map, nullptr);
}

const UnknownIntegrateStats& UnknownObstacleMap::integrate_impl(const std::vector<Vec3>& cloud_W,
                                                                 const Vec3& sensor_origin_W, double stamp_s,
                                                                 const DistanceQuery* static_map,
                                                                 const DepthFrame* frame) {
  stats_ = {};
  stats_.input_points = cloud_W.size();
  if (!problems_.empty() || !all_finite(sensor_origin_W) || !std::isfinite(stamp_s) ||
      sensor_origin_W.norm() > kMaxOriginNorm_m) {
    stats_.status = IntegrateStatus::InvalidInput;
    return stats_;
  }
  bool changed = false;
  if (params_.memory == ObstacleMemory::Raycast) {
    // Clearing first, so a voxel seen through and re-observed in this frame is kept.
    if (frame) stats_.cleared = remove_seen_through(*frame, stamp_s);
    changed = stats_.cleared > 0;
  } else {
    // TTL first, so a voxel re-observed in this frame but older than the TTL is re-inserted.
    const double ttl = params_.ttl_s;
    const auto end = std::remove_if(voxels_.begin(), voxels_.end(),
                                    [&](const Voxel& v) { return stamp_s - v.stamp_s >= ttl; });
    stats_.expired = static_cast<std::size_t>(voxels_.end() - end);
    voxels_.erase(end, voxels_.end());
    changed = stats_.expired > 0;
  }

  // 1-2: finite and within the range of interest (squared ranges, inclusive bounds).
  const double rmin2 = params_.range_min_m * params_.range_min_m;
  const double rmax2 = params_.range_max_m * params_.range_max_m;
  voxels_of_frame_.clear();
  const InRangeCounts dropped =
      accumulate_in_range(cloud_W, sensor_origin_W, rmin2, rmax2, params_.voxel_size_m, voxels_of_frame_);
  stats_.dropped_non_finite = dropped.non_finite;
  stats_.dropped_range = dropped.out_of_range;
  // 3: centroid per voxel, its points summed in index order (deterministic), in key order.
  frame_.clear();
  for (const VoxelAccumulator::Cell& cell : voxels_of_frame_.sorted()) {
    ++stats_.frame_voxels;
    const Vec3 c = cell.sum / static_cast<double>(cell.count);
    // 4: known static obstacle?
    if (static_map && static_map->any_closer_than(c, params_.static_detection_threshold_m)) {
      ++stats_.dropped_static;
    } else {
      frame_.push_back({cell.key, c, stamp_s});
    }
  }
  stats_.kept = frame_.size();

  // 5: sorted merge of the stored set and this frame (both key-sorted, unique keys).
  merged_.clear();
  merged_.reserve(voxels_.size() + frame_.size());
  std::size_t a = 0, b = 0;
  while (a < voxels_.size() || b < frame_.size()) {
    if (b == frame_.size() || (a < voxels_.size() && voxels_[a].key < frame_[b].key)) {
      merged_.push_back(voxels_[a++]);
    } else if (a == voxels_.size() || frame_[b].key < voxels_[a].key) {
      merged_.push_back(frame_[b++]);
      ++stats_.inserted;
      changed = true;
    } else {  // same voxel: the newer observation wins
      if (frame_[b].stamp_s >= voxels_[a].stamp_s) {
        if (frame_[b].centroid_W != voxels_[a].centroid_W) changed = true;
        merged_.push_back(frame_[b]);
        ++stats_.refreshed;
      } else {
        merged_.push_back(voxels_[a]);
      }
      ++a, ++b;
    }
  }
  voxels_.swap(merged_);
  stats_.evicted = evict_over_capacity();
  if (stats_.evicted > 0) changed = true;
  if (changed) rebuild_query();
  return stats_;
}

}  // namespace omnidwa
