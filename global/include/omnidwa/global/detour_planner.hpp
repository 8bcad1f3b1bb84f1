#pragma once
// The OMPL implementation of core's PathRecovery (path_recovery.hpp, issue 14): a detour from
// the current pose to a point of the global path beyond the blockage, through the whole static
// map and the current O_u (eq. 1 of the sphere model, pose_validity.hpp).
//
// Attempt k (0-based) of a stall at arc length s:
//   rejoin    the first pose of the global path at or after s + rejoin_ahead_m (k + 1) (clamped
//             to the goal) that is valid, searched in 0.1 m steps up to the goal;
//   box       the bounding box of the current position, the rejoin point and the global path
//             between them, grown by search_margin_m (k + 1) on every axis;
//   search    plan_path (path_planner.hpp) with the recovery's iterations and time budget, the
//             planner kind, spacing and seed of the base params (the seed advanced per call);
//   retreat   when that search fails and the request has a trail (RecoveryParams::retreat_max_m
//             > 0): back along the flown poses, each step re-checked with the bare spheres, to
//             the first pose at least 0.3 m back whose level pose is clear of every margin; the
//             same search from there (and once more 1 m farther back); the detour is then the
//             trail back to it followed by the searched path;
//   observed  with O_u on (request.observed set), the detour's waypoints count as seen while
//             within the vehicle's reach radius of the current position, on the retreat, or observed free
//             (ObservedSpace::observed_free with the inflated bounding radius as margin);
//             observed_m is the detour length up to the first unseen waypoint, and an attempt
//             with observed_m < min_observed_m fails.
#include <cstdint>

#include "omnidwa/global/path_planner.hpp"
#include "omnidwa/path_recovery.hpp"
#include "omnidwa/vehicle.hpp"

namespace omnidwa::global {

class DetourPlanner final : public PathRecovery {
 public:
  DetourPlanner(VehicleModel vehicle, GlobalPlannerParams base = {});
  RecoveryResult plan_detour(const RecoveryRequest& request) override;
  int calls() const { return calls_; }

 private:
  VehicleModel vehicle_;
  GlobalPlannerParams base_;
  int calls_ = 0;
};

}  // namespace omnidwa::global
