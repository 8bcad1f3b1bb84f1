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
  for (const auto& v : voxels_)
    if (confirmed(v)) pts.push_back(v.centroid_W);
  confirmed_ = pts.size();
  query_ = std::make_unique<KdTreeMap>(std::move(pts));
  ++revision_;
}

template <class Pred>
bool UnknownObstacleMap::remove_voxels(Pred pred, std::size_t& removed) {
  bool confirmed_removed = false;
  const auto end = std::remove_if(voxels_.begin(), voxels_.end(), [&](const Voxel& v) {
    if (!pred(v)) return false;
    if (confirmed(v)) confirmed_removed = true;
    return true;
  });
  removed = static_cast<std::size_t>(voxels_.end() - end);
  voxels_.erase(end, voxels_.end());
  return confirmed_removed;
}

std::size_t UnknownObstacleMap::drop_unconfirmed(double now_s) {
  if (params_.confirm_frames <= 1) return 0;
  const double window = params_.confirm_window_s;
  std::size_t removed = 0;
  (void)remove_voxels([&](const Voxel& v) { return !confirmed(v) && now_s - v.first_s >= window; }, removed);
  return removed;
}

std::size_t UnknownObstacleMap::expire(double now_s) {
  if (!std::isfinite(now_s) || !problems_.empty()) return 0;
  (void)drop_unconfirmed(now_s);  // candidates were never in O_u: not counted, no rebuild
  if (params_.memory != ObstacleMemory::Ttl) return 0;
  const double ttl = params_.ttl_s;
  std::size_t removed = 0;
  if (remove_voxels([&](const Voxel& v) { return now_s - v.stamp_s >= ttl; }, removed)) rebuild_query();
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
  std::size_t removed = 0;
  if (remove_voxels([&](const Voxel& v) { return !((v.centroid_W - centre_W).cwiseAbs().maxCoeff() <= h); }, removed))
    rebuild_query();
  return removed;
}

std::size_t UnknownObstacleMap::clear_seen_through(const DepthFrame& frame, double stamp_s) {
  if (params_.memory != ObstacleMemory::Raycast || !problems_.empty() || !std::isfinite(stamp_s) ||
      !frame.valid())
    return 0;
  const std::size_t removed = remove_seen_through(frame, stamp_s);
  if (confirmed_removed_) rebuild_query();
  return removed;
}

std::size_t UnknownObstacleMap::remove_seen_through(const DepthFrame& frame, double stamp_s) {
  confirmed_removed_ = false;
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
  std::size_t removed = 0;
  confirmed_removed_ = remove_voxels(seen_through, removed);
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
  bool changed = false;  // the confirmed set (the query) changed
  if (params_.memory == ObstacleMemory::Raycast) {
    // Clearing first, so a voxel seen through and re-observed in this frame is kept.
    if (frame) stats_.cleared = remove_seen_through(*frame, stamp_s);
    changed = stats_.cleared > 0 && confirmed_removed_;
  } else {
    // TTL first, so a voxel re-observed in this frame but older than the TTL is re-inserted.
    const double ttl = params_.ttl_s;
    changed = remove_voxels([&](const Voxel& v) { return stamp_s - v.stamp_s >= ttl; }, stats_.expired);
  }
  // Candidates whose window has passed go before the merge: a late re-observation starts over.
  stats_.unconfirmed_dropped = drop_unconfirmed(stamp_s);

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
      frame_.push_back({cell.key, c, stamp_s, 1, stamp_s});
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
      if (confirmed(frame_[b])) changed = true;
      merged_.push_back(frame_[b++]);
      ++stats_.inserted;
    } else {  // same voxel: the newer observation wins
      if (frame_[b].stamp_s >= voxels_[a].stamp_s) {
        Voxel v = frame_[b];
        const Voxel& old = voxels_[a];
        v.hits = std::min(old.hits + 1, std::max(params_.confirm_frames, 1));
        v.first_s = old.first_s;
        if (confirmed(v)) {
          if (!confirmed(old)) {
            ++stats_.confirmed;
            changed = true;
          } else if (v.centroid_W != old.centroid_W) {
            changed = true;
          }
        }
        merged_.push_back(v);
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
