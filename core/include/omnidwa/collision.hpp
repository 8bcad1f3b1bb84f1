#pragma once
// The collision predicate of eq. 1 (eq:threshold): a rollout is invalid if, at any of
// its K poses j, any inflated sphere i has an obstacle point o_k with
// |p_{j,i} - o_k| < r_inf,i (strict, see obstacle_map.hpp for the exact boundary rule).
#include <cstdint>
#include <span>
#include <vector>

#include "omnidwa/obstacle_map.hpp"
#include "omnidwa/rollout.hpp"
#include "omnidwa/vehicle.hpp"

namespace omnidwa {

struct CollisionOptions {
  //! Test the inflated bounding sphere first; if it is clear, all spheres are clear.
  //! Never changes an answer (each inflated sphere lies inside the inflated bounding
  //! sphere); only saves queries. Off = the paper's per-sphere test.
  bool bounding_sphere_early_out = false;
};

class CollisionChecker {
 public:
  explicit CollisionChecker(const VehicleModel& vehicle, CollisionOptions options = {});

  //! Index of the first pose (0..K-1) at which rollout i violates eq. 1 against `map`,
  //! or -1 if it is valid. Thread-safe; no allocation.
  int first_collision(const RolloutBatch& rollouts, std::size_t i, const DistanceQuery& map) const;

  //! True if the vehicle at pose T violates eq. 1 against `map`.
  bool pose_collides(const Pose& T_W_B, const DistanceQuery& map) const;

  //! Runs first_collision for every rollout in [first, last) into first_hit[i].
  void check(const RolloutBatch& rollouts, const DistanceQuery& map, std::span<int> first_hit,
             std::size_t first, std::size_t last) const;

  std::size_t sphere_count() const { return centers_B_.size(); }

 private:
  std::vector<Vec3> centers_B_;
  std::vector<double> r_inf_;
  Vec3 bound_center_B_;
  double bound_r_inf_;
  CollisionOptions options_;
};

//! Brute-force oracle for tests: same predicate, every sphere against every point.
int first_collision_brute_force(const VehicleModel& vehicle, const RolloutBatch& rollouts,
                                std::size_t i, const std::vector<Vec3>& points);

}  // namespace omnidwa
