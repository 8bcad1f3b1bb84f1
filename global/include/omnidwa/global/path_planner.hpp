#pragma once
// Global path planning with OMPL (issue 14): RRT*, Informed RRT* or BIT* over position and yaw
// (R^3 x SO(2); roll and pitch are zero, so every pose is inside any tilt envelope), validity =
// eq. 1 of the sphere model against the static map (and O_u) (pose_validity.hpp), motions
// checked at a sphere-displacement resolution <= the inflation margin; a dense 6-D waypoint
// path out (<= spacing_m apart, shortcut and B-spline smoothed, yaw interpolated), every
// segment of which is re-checked before it is returned. docs/global-planning.md.
//
// Deterministic: the planner stops after `iterations` of its own iterations (RRT*: samples;
// BIT*: its main-loop iterations; RRT-Connect: uniform samples drawn) and every random draw
// comes from generators seeded from `seed` (OMPL's global RNG::setSeed is not used: trials
// plan on several threads). The time
// budget time_s is a wall-clock cap on top: when it cuts the search, the result says so
// (budget_hit) and is no longer reproducible across machines.
// OMPL stays out of this header.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "omnidwa/global_path.hpp"
#include "omnidwa/obstacle_map.hpp"
#include "omnidwa/vehicle.hpp"

namespace omnidwa::global {

//! RrtConnect: bidirectional RRT, not optimal (the result is shortcut and smoothed like the
//! others): finds a feasible way through clutter in a fraction of BIT*'s time; the stall
//! recovery's default. The others are asymptotically optimal.
enum class PlannerKind { RrtStar, InformedRrtStar, BitStar, RrtConnect };
const char* to_string(PlannerKind k);  //!< "rrtstar", "informed_rrtstar", "bitstar", "rrtconnect"
//! Parses the names of to_string; false for anything else.
bool parse_planner_kind(std::string_view name, PlannerKind* kind);

struct GlobalPlannerParams {
  PlannerKind planner = PlannerKind::BitStar;
  double time_s = 1.0;            //!< wall-clock cap of the search [s] (> 0)
  int iterations = 4000;          //!< the deterministic stop (>= 1)
  std::uint64_t seed = 1;
  double spacing_m = 0.1;         //!< dense output: consecutive waypoints at most this apart
  double motion_resolution_m = 0; //!< max sphere displacement between checked poses; 0 = inflation_m
  double yaw_weight_m_per_rad = 0.3;  //!< the metric: |dp| + this |dyaw|
  double range_m = 1.0;           //!< RRT*, RRT-Connect: longest motion added at once (0 = OMPL's default)
  bool smooth = true;             //!< shortcut + B-spline (both keep validity)
  //! Added to r_inf against the unknown set only (0: eq. 1), ramped up from what the start
  //! has (PoseValidity::ramp_margin_from).
  double unknown_margin_m = 0.0;
  double unknown_margin_ramp_per_m = 1.0;  //!< the ramp's rate (PoseValidity::ramp_margin_from), > 0
  double margin_hold_m = 0.0;              //!< ... and its hold distance, >= 0
  //! The ramps start from this pose (e.g. the stalled vehicle's true, tilted pose) instead of
  //! the start's level pose.
  bool has_ramp_origin = false;
  Pose ramp_origin_W;
  //! Ramp the static map's inflation in too (PoseValidity::ramp_margin_from static_too): a
  //! start inside the inflation margin is admitted (a stalled vehicle); off: a start in the
  //! inflation margin is start_in_collision (eq. 1).
  bool admit_start_in_inflation = false;
  //! Orientation out: yaw along the path's tangent (the camera looks where the vehicle goes),
  //! blended from the start's yaw and into the goal's over blend_m; kept only if the re-yawed
  //! path passes the same final check, else the planned yaw. false: the planned yaw.
  bool tangent_yaw = true;
  //! Instead of the tangent: the goal's yaw from blend_m on (blended from the start's before):
  //! the camera keeps looking the way the mission goes (detours around an unknown obstacle keep
  //! it in view). Kept only if it passes the final check, like tangent_yaw; if not, the tangent's
  //! yaw is tried next.
  bool goal_yaw = false;
  double blend_m = 1.0;
  Vec3 bounds_lo_W = Vec3::Constant(-10.0);  //!< the search box (positions)
  Vec3 bounds_hi_W = Vec3::Constant(10.0);
  //! Every problem, naming the field (prefix + name) and value.
  std::vector<std::string> validate(const std::string& prefix = "") const;
};

enum class PlanPathStatus { Ok, StartInCollision, GoalInCollision, OutOfBounds, NoPath, InvalidInput };
const char* to_string(PlanPathStatus s);

struct PathPlanResult {
  PlanPathStatus status = PlanPathStatus::InvalidInput;
  std::string message;                //!< names the problem (which sphere, which point)
  std::vector<Waypoint> waypoints;    //!< status Ok: dense, start first, goal last
  double length_m = 0.0;              //!< position length of waypoints
  double raw_length_m = 0.0;          //!< of the planner's own solution
  double time_s = 0.0;                //!< wall-clock of the search
  int iterations = 0;
  bool budget_hit = false;            //!< the time cap stopped the search before `iterations`
  bool smoothed = false;              //!< the smoothed path passed the final check
  bool tangent_yaw = false;           //!< a re-yawed orientation (goal's or tangent's) passed the final check
  bool ok() const { return status == PlanPathStatus::Ok; }
};

//! Plans from start to goal (their yaw is kept, roll and pitch dropped: the level poses are the
//! ones checked). Maps not owned; unknown may be null. Never throws; bad params -> InvalidInput.
PathPlanResult plan_path(const VehicleModel& vehicle, const DistanceQuery& static_map, const DistanceQuery* unknown,
                         const Pose& start_W, const Pose& goal_W, const GlobalPlannerParams& params);

//! The level pose with T's yaw (heading of body x projected on the xy plane).
Pose level_pose(const Pose& T);

}  // namespace omnidwa::global
