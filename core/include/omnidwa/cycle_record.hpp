#pragma once
// The log schema's records, as plain structs: what one planning cycle of the AutonomyStack
// did (CycleRecord) and the supervisor's transitions (Transition, supervisor.hpp: the event
// records). The JSON form (field names, enums by name) is io/include/omnidwa/io/log_schema.hpp;
// every field, with units and frames, is documented in docs/log.md.
#include <cstddef>
#include <optional>
#include <vector>

#include "omnidwa/geometry.hpp"
#include "omnidwa/rollout_log.hpp"
#include "omnidwa/supervisor.hpp"

namespace omnidwa {

//! One planning cycle (AutonomyStack::plan). The transitions of the cycle are
//! out.transitions_this_step (each one an event record, written before the cycle record).
struct CycleRecord {
  double t = 0.0;               //!< cycle time [s] (the odometry's stamp)
  VehicleState state;           //!< the odometry the cycle planned from (T_W_B, twist in B)
  SupervisorOutput out;         //!< command (B), state, mode, the DWA's and evasion's results
  std::size_t threats = 0;      //!< threat messages given to the supervisor this cycle
  std::size_t unknown_points = 0;    //!< |O_u| (voxels) after this cycle's expiry
  std::size_t local_map_points = 0;  //!< points of the local static map used this cycle
  double planning_time_s = 0.0; //!< wall time of Supervisor::step (diagnostic, not deterministic)
  //! facing.rule relevant ran this cycle (O_u not empty): the number of relevant O_u points
  //! (the ones eqs. 7-9 see) and the "ahead" axis d (W, unit; zero when undefined). Written when set.
  std::optional<std::size_t> relevant_unknown_points;
  Vec3 facing_axis_W = Vec3::Zero();
  //! robustness.disturbance.compensation on: the velocity offset subtracted from the planned
  //! command this cycle [m/s, W] (zero within the dead band; out.command is the command sent).
  std::optional<Vec3> disturbance_W;
  //! Known to a simulator only (the stack leaves them empty; written when set):
  std::optional<double> cross_track_m;  //!< distance of the vehicle to the path [m]
  std::optional<double> clearance_m;    //!< ground-truth minimum clearance since the last cycle [m]
  //! Optional content, filled by the caller (the simulator: the scenario's log block) and
  //! written when set; the stack leaves them empty:
  RolloutLog rollouts;  //!< log.rollouts: the cycle's logged rollouts (Planner::log_rollouts); written when not empty
  std::size_t unknown_sample_stride = 0;  //!< log.unknown_sample: every stride-th O_u voxel; 0 = not written
  std::vector<Vec3> unknown_sample_W;     //!< ... those voxel centres (W)
  bool threat_messages_logged = false;       //!< log.threats: write threat_messages
  std::vector<ThreatMessage> threat_messages;  //!< ... the cycle's threat messages from its source
};

}  // namespace omnidwa
