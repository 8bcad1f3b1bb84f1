#include "omnidwa/collision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace omnidwa {

CollisionChecker::CollisionChecker(const VehicleModel& vehicle, CollisionOptions options)
    : options_(options) {
  for (std::size_t i = 0; i < vehicle.spheres.size(); ++i) {
    centers_B_.push_back(vehicle.spheres[i].center_B);
    r_bare_.push_back(vehicle.spheres[i].radius_m);
    r_inf_.push_back(vehicle.inflated_radius(i));
  }
  const Sphere b = vehicle.bounding_sphere();
  bound_center_B_ = b.center_B;
  bound_r_bare_ = b.radius_m;
  set_inflation(vehicle.inflation_m);
}

void CollisionChecker::set_inflation(double inflation_m) {
  inflation_ = inflation_m;
  reach_ = 0.0;
  for (std::size_t i = 0; i < centers_B_.size(); ++i) {
    r_inf_[i] = r_bare_[i] + inflation_m;
    reach_ = std::max(reach_, centers_B_[i].norm() + r_inf_[i]);
  }
  bound_r_inf_ = bound_r_bare_ + inflation_m;
}

double CollisionChecker::bare_clearance(const Pose& T, const DistanceQuery& map) const {
  if (map.size() == 0) return std::numeric_limits<double>::infinity();
  const Mat3 R = T.q_W_B.toRotationMatrix();
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < centers_B_.size(); ++s)
    d = std::min(d, std::sqrt(map.nearest_squared(T.p_W + R * centers_B_[s])) - r_bare_[s]);
  return d;
}

bool CollisionChecker::pose_collides(const Pose& T, const DistanceQuery& map) const {
  const Mat3 R = T.q_W_B.toRotationMatrix();
  if (options_.bounding_sphere_early_out &&
      !map.any_closer_than(T.p_W + R * bound_center_B_, bound_r_inf_))
    return false;
  for (std::size_t s = 0; s < centers_B_.size(); ++s)
    if (map.any_closer_than(T.p_W + R * centers_B_[s], r_inf_[s])) return true;  // eq. 1
  return false;
}

int CollisionChecker::first_collision(const RolloutBatch& rollouts, std::size_t i,
                                      const DistanceQuery& map) const {
  if (map.size() == 0) return -1;
  for (std::size_t k = 0; k < rollouts.poses_per_rollout; ++k)
    if (pose_collides(rollouts.pose(i, k), map)) return static_cast<int>(k);
  return -1;
}

void CollisionChecker::check(const RolloutBatch& rollouts, const DistanceQuery& map,
                             std::span<int> first_hit, std::size_t first, std::size_t last) const {
  for (std::size_t i = first; i < last; ++i) first_hit[i] = first_collision(rollouts, i, map);
}

int first_collision_brute_force(const VehicleModel& vehicle, const RolloutBatch& rollouts,
                                std::size_t i, const std::vector<Vec3>& points) {
  for (std::size_t k = 0; k < rollouts.poses_per_rollout; ++k) {
    const Pose T = rollouts.pose(i, k);
    for (std::size_t s = 0; s < vehicle.spheres.size(); ++s) {
      const Vec3 c = T.p_W + T.q_W_B.toRotationMatrix() * vehicle.spheres[s].center_B;
      const double r = vehicle.inflated_radius(s);
      for (const auto& o : points)
        if (squared_distance(c, o) < r * r) return static_cast<int>(k);
    }
  }
  return -1;
}

}  // namespace omnidwa
