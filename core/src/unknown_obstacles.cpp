#include "omnidwa/unknown_obstacles.hpp"
#include "omnidwa/config/reactive_settings.hpp"
#include "omnidwa/validation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "omnidwa/vehicle.hpp"  // format_number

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
  if (!std::isfinite(now_s) || !problems_.empty()) return 0;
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

const UnknownIntegrateStats& UnknownObstacleMap::integrate(const std::vector<Vec3>& cloud_W,
                                                            const Vec3& sensor_origin_W, double stamp_s,
                                                            const DistanceQuery* static_map) {
  stats_ = {};
  stats_.input_points = cloud_W.size();
  if (!problems_.empty() || !all_finite(sensor_origin_W) || !std::isfinite(stamp_s) ||
      sensor_origin_W.norm() > kMaxOriginNorm_m) {
    stats_.status = IntegrateStatus::InvalidInput;
    return stats_;
  }
  bool changed = false;
  // TTL first, so a voxel re-observed in this frame but older than the TTL is re-inserted.
  {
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
  keyed_.clear();
  for (std::size_t i = 0; i < cloud_W.size(); ++i) {
    const Vec3& p = cloud_W[i];
    if (!all_finite(p)) {
      ++stats_.dropped_non_finite;
      continue;
    }
    const double r2 = squared_distance(p, sensor_origin_W);
    if (r2 < rmin2 || r2 > rmax2) {
      ++stats_.dropped_range;
      continue;
    }
    keyed_.emplace_back(voxel_key(p, params_.voxel_size_m), i);
  }
  // 3: centroid per voxel; sorted by (key, index) so sums are accumulated deterministically.
  std::sort(keyed_.begin(), keyed_.end());
  frame_.clear();
  for (std::size_t i = 0; i < keyed_.size();) {
    std::size_t j = i;
    Vec3 sum = Vec3::Zero();
    while (j < keyed_.size() && keyed_[j].first == keyed_[i].first) sum += cloud_W[keyed_[j++].second];
    ++stats_.frame_voxels;
    const Vec3 c = sum / static_cast<double>(j - i);
    // 4: known static obstacle?
    if (static_map && static_map->any_closer_than(c, params_.static_detection_threshold_m)) {
      ++stats_.dropped_static;
    } else {
      frame_.push_back({keyed_[i].first, c, stamp_s});
    }
    i = j;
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
