#include "omnidwa/local_map.hpp"
#include "omnidwa/config/reactive_settings.hpp"
#include "omnidwa/validation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "omnidwa/vehicle.hpp"

namespace omnidwa {

const char* to_string(StaticBackend b) { return b == StaticBackend::KdTree ? "kdtree" : "distance-field"; }

std::vector<std::string> LocalMapParams::validate() const {
  std::vector<std::string> p = config::range_problems(*this, "local_map");
  if (std::isfinite(refresh_distance_m) && refresh_distance_m >= radius_m)
    p.push_back("local_map.local_refresh_m must be < local_radius_m (" + format_number(radius_m) + "), got " +
                format_number(refresh_distance_m));
  if (background && std::isfinite(background_slack_m) && refresh_distance_m + background_slack_m >= radius_m)
    p.push_back("local_map.background_slack_m: local_refresh_m + background_slack_m must be < local_radius_m (" +
                format_number(radius_m) + "), got " + format_number(background_slack_m));
  return p;
}


LocalMap::LocalMap(std::vector<Vec3> static_points_W, LocalMapParams params) : params_(params) {
  throw_if_invalid(params_.validate(), "LocalMap");
  check_obstacle_points(static_points_W, "LocalMap");
  global_ = std::make_shared<KdTreeMap>(std::move(static_points_W));
  local_ = std::make_shared<KdTreeMap>(std::vector<Vec3>{});
}

LocalMap::~LocalMap() {
  if (pending_.valid()) pending_.wait();
}

LocalMap::Built LocalMap::build(const Vec3& p_W) const {
  std::vector<Vec3> pts;
  global_->for_each_within(p_W, params_.radius_m, [&](const Vec3& o) { pts.push_back(o); });
  // Deterministic order whatever the tree's traversal: sort lexicographically.
  std::sort(pts.begin(), pts.end(), [](const Vec3& a, const Vec3& b) {
    if (a.x() != b.x()) return a.x() < b.x();
    if (a.y() != b.y()) return a.y() < b.y();
    return a.z() < b.z();
  });
  Built b{p_W, nullptr};
  if (params_.backend == StaticBackend::DistanceField) {
    const double half = params_.field_half_extent_m > 0.0 ? std::min(params_.field_half_extent_m, params_.radius_m) : params_.radius_m;
    b.map = std::make_shared<FieldBackedMap>(std::move(pts), p_W, DistanceFieldParams{params_.field_cell_m, half, half < params_.radius_m});
  } else {
    b.map = std::make_shared<KdTreeMap>(std::move(pts));
  }
  return b;
}

void LocalMap::swap_in(Built b) {
  local_ = std::move(b.map);
  center_W_ = b.center;
  initialised_ = true;
  ++rebuilds_;
}

void LocalMap::rebuild(const Vec3& p_W) {
  if (!all_finite(p_W))
    throw std::invalid_argument("LocalMap::rebuild: centre " + format_vec(p_W) + " is not finite");
  if (pending_.valid()) pending_.wait(), pending_ = {};
  swap_in(build(p_W));
}

bool LocalMap::update(const Vec3& p_W) {
  if (!all_finite(p_W)) return false;  // a bad state must not move (or break) the local set
  if (!initialised_) {
    rebuild(p_W);
    return true;
  }
  bool swapped = false;
  // A background build is swapped in once the vehicle is half the slack from where it was
  // started, waiting for it if needed: a point fixed by the trajectory, not by when the thread
  // finished, so that the local set in use (and the log's local_map_points) is the same in
  // every run of a flight. Decisions never depend on it (the class comment's exactness).
  if (pending_.valid() && (p_W - pending_at_W_).norm() >= 0.5 * params_.background_slack_m) {
    if (pending_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) ++waits_;
    swap_in(pending_.get());
    swapped = true;
  }
  const double moved = (p_W - center_W_).norm();
  if (moved <= params_.refresh_distance_m) return swapped;
  if (!params_.background) {
    swap_in(build(p_W));
    return true;
  }
  if (!pending_.valid()) {
    pending_at_W_ = p_W;
    pending_ = std::async(std::launch::async, [this, p_W] { return build(p_W); });
  }
  if (moved > params_.refresh_distance_m + params_.background_slack_m) {
    ++waits_;  // beyond the slack: the old set is no longer exact enough, wait for the new one
    swap_in(pending_.get());
    swapped = true;
    if ((p_W - center_W_).norm() > params_.refresh_distance_m) rebuild(p_W);
  }
  return swapped;
}

}  // namespace omnidwa
