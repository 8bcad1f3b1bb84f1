#include "omnidwa/local_map.hpp"

#include <algorithm>
#include <cmath>

#include "omnidwa/vehicle.hpp"

namespace omnidwa {

std::vector<std::string> LocalMapParams::validate() const {
  std::vector<std::string> p;
  if (!std::isfinite(radius_m) || radius_m <= 0.0)
    p.push_back("local_map.radius_m must be finite and > 0, got " + std::to_string(radius_m));
  if (!std::isfinite(refresh_distance_m) || refresh_distance_m < 0.0 || refresh_distance_m >= radius_m)
    p.push_back("local_map.refresh_distance_m must be finite, >= 0 and < radius_m, got " +
                std::to_string(refresh_distance_m));
  return p;
}

LocalMap::LocalMap(std::vector<Vec3> static_points_W, LocalMapParams params) : params_(params) {
  throw_if_invalid(params_.validate(), "LocalMap");
  global_ = std::make_unique<KdTreeMap>(std::move(static_points_W));
  local_ = std::make_unique<KdTreeMap>(std::vector<Vec3>{});
}

void LocalMap::rebuild(const Vec3& p_W) {
  std::vector<Vec3> pts;
  global_->for_each_within(p_W, params_.radius_m, [&](const Vec3& o) { pts.push_back(o); });
  // Deterministic order whatever the tree's traversal: sort lexicographically.
  std::sort(pts.begin(), pts.end(), [](const Vec3& a, const Vec3& b) {
    if (a.x() != b.x()) return a.x() < b.x();
    if (a.y() != b.y()) return a.y() < b.y();
    return a.z() < b.z();
  });
  local_ = std::make_unique<KdTreeMap>(std::move(pts));
  center_W_ = p_W;
  initialised_ = true;
  ++rebuilds_;
}

bool LocalMap::update(const Vec3& p_W) {
  if (initialised_ && (p_W - center_W_).norm() <= params_.refresh_distance_m) return false;
  rebuild(p_W);
  return true;
}

}  // namespace omnidwa
