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
  //! Whole-rollout bound (beyond the paper): the body origin of a constant body twist moves at
  //! the speed |v_B|, so every inflated sphere of every pose up to time t lies within
  //! |v_B| t + rho of the start position (rho = reach_radius()). If the start position's exact
  //! clearance d0 to the map is >= |v_B| H + rho + 1e-9 m, the whole rollout is valid under
  //! eq. 1 without a single query (the 1e-9 m covers the rounding of the computed poses and
  //! distances, ~1e-15 m). Never changes an answer. Used by the planner, which measures d0
  //! once per cycle.
  bool rollout_bound_early_out = false;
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
  //! rho = max over spheres of |c_i| + r_inf,i: a ball of this radius around the body origin
  //! holds every inflated sphere.
  double reach_radius() const { return reach_; }
  //! The whole-rollout bound (CollisionOptions::rollout_bound_early_out): true if a rollout of
  //! speed |v_B| over horizon H from a start position with clearance >= d0 (exact or a lower bound) is certainly
  //! valid. Always false when the option is off.
  bool rollout_clear_by_bound(double start_clearance_m, double speed_mps, double horizon_s) const {
    return options_.rollout_bound_early_out && speed_mps * horizon_s + reach_ + 1e-9 <= start_clearance_m;
  }
  const CollisionOptions& options() const { return options_; }

  //! The inflation margin in use [m] (the vehicle's unless set_inflation changed it).
  double inflation() const { return inflation_; }
  //! Checks with every sphere's radius + `inflation_m` (>= 0) from now on, instead of the
  //! vehicle's margin (PlannerConfig::margin_recovery). No allocation.
  void set_inflation(double inflation_m);
  //! The smallest clearance of the UN-inflated spheres at pose T to `map`: min over spheres of
  //! |c_i - nearest| - r_i [m] (negative when a sphere holds a point; +inf for an empty map).
  double bare_clearance(const Pose& T_W_B, const DistanceQuery& map) const;

 private:
  std::vector<Vec3> centers_B_;
  std::vector<double> r_bare_;
  std::vector<double> r_inf_;
  Vec3 bound_center_B_;
  double bound_r_bare_ = 0.0;
  double bound_r_inf_;
  double inflation_ = 0.0;
  double reach_ = 0.0;
  CollisionOptions options_;
};

//! Brute-force oracle for tests: same predicate, every sphere against every point.
int first_collision_brute_force(const VehicleModel& vehicle, const RolloutBatch& rollouts,
                                std::size_t i, const std::vector<Vec3>& points);

}  // namespace omnidwa
