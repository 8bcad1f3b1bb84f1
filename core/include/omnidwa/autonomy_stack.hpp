#pragma once
// The robot's whole onboard pipeline behind one class, so the simulator's closed loop and a
// robot node (ROS) drive the same code:
//
//   depth frame (points in W, camera origin, stamp) --on_depth_frame-->  O_u (voxels, TTL)
//                                                   \-- non-static points -> clusters -> tracker
//   threat messages (external, "artificial") --on_threats-->  latest set
//   path --set_path-->  GlobalPath
//   odometry (t, T_W_B, twist_B) --plan-->  O_u expiry, local-map refresh, threats (tracker or
//                                           the latest set), Supervisor::step (evasion | 6D-DWA)
//                                           -> command (body twist) + CycleRecord
//
// Order of operations (kept exactly: the simulator's flights are bit-exact with it):
//   on_depth_frame(t, points_W, origin_W):
//     1. O_u.integrate(points_W, origin_W, t, static map) (points near O_obs are de-duplicated
//        against the whole static map);
//     2. threat source Tracker only: the frame's points within range_max_m of the origin and
//        not within static_detection_threshold_m of O_obs -> euclidean_clusters(cluster
//        tolerance, min points) -> ThreatTracker::update(centroids, radii, t).
//   plan(t, odometry):
//     1. with unknown obstacles on: O_u.expire(t);
//     2. LocalMap::update(position);
//     3. threats: Tracker -> ThreatTracker::threats(t); Artificial -> the set of the last
//        on_threats call (kept until replaced; send an empty set to clear); None -> none;
//     4. Supervisor::step(t, odometry, path, {local map, O_u if on}, threats, rng) (timed).
// The stack's random generator (the planner's sampling) is seeded at construction; a frame
// or a threat message draws nothing from it.
//
// Options beyond the paper (issue 13; on by default, off in the `faithful` profile, and then
// the order above is exact):
//   prediction (state_prediction.hpp, issue 15): latency compensation and the odometry
//     watchdog. plan(t, odometry, t_odometry): when the odometry is older than
//     odometry_timeout_s and odometry_loss is Brake, steps 2-4 are skipped and the command is
//     the zero twist (out.planned false, out.message says why; the supervisor's state is
//     kept). Else, with latency_compensation and (latency_s > 0 or t_odometry < t), the
//     supervisor (and stall recovery) get predict_state(odometry, t_odometry, t + latency_s)
//     and the time t + latency_s: the command is planned for when it takes effect. Every
//     command is remembered (CommandHistory) for the prediction. With latency_s 0 and fresh
//     odometry the order above is exact.
//   prediction.disturbance.compensation (disturbance_observer.hpp, issue 15): at the start of
//     plan(), DisturbanceObserver::update(t_odometry, odometry, the commands sent); at the
//     end, the command (planned by the supervisor, remembered for the prediction as planned)
//     is sent minus the estimated offset (DisturbanceObserver::compensate, at the planned
//     state's attitude) and CycleRecord::disturbance_W is set. An estimate within the dead
//     band sends the planned command bit for bit. The brake of a lost odometry is not changed.
//   supervisor.threat_memory (threat_memory.hpp): in plan(), after step 3, ThreatMemory::
//     update(t, threats, position) -> the supervisor gets the reported AND the remembered
//     threats; the DWA's hard O_u set (Obstacles::unknown) becomes O_u plus the threats'
//     avoidance volume over the planner's horizon (a KD-tree rebuilt per cycle while any
//     threat is remembered; the soft terms keep seeing O_u alone through unknown_costs); the
//     evasion planner gets the WHOLE static map (LocalMap::global(), floor and ceiling
//     included) and O_u without the volume. on_depth_frame(t, DepthFrame) drops the
//     remembered threats the frame sees through (ThreatMemory::observe).
//   facing.rule Relevant (facing_rule.hpp): the soft terms and the Agile switch see only the
//     relevant O_u points (ahead along the path, or within the braking distance), through
//     Obstacles::unknown_costs; the direction comes from a PathTracker of the stack's own.
//   on_depth_frame(t, DepthFrame): O_u.integrate(frame, t, static map) (Ttl: the same as the
//     point overload), the tracker's clusters from frame.points_W, then the memory's check.
//
// Invalid input never throws from these calls: a frame with a non-finite origin or stamp is
// ignored by O_u (non-finite points are dropped), non-finite odometry gives the supervisor's
// zero twist with a message (CycleRecord::out.message), a planner InvalidInput is reported in
// out.plan.status. Setup problems (invalid configs) are in problems(); the supervisor then
// commands a zero twist.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "omnidwa/cycle_record.hpp"
#include "omnidwa/depth_frame.hpp"
#include "omnidwa/disturbance_observer.hpp"
#include "omnidwa/evasion.hpp"
#include "omnidwa/facing_rule.hpp"
#include "omnidwa/global_path.hpp"
#include "omnidwa/local_map.hpp"
#include "omnidwa/observed_space.hpp"
#include "omnidwa/path_recovery.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa/sampler.hpp"
#include "omnidwa/state_prediction.hpp"
#include "omnidwa/supervisor.hpp"
#include "omnidwa/threat_memory.hpp"
#include "omnidwa/tracking.hpp"
#include "omnidwa/unknown_obstacles.hpp"

namespace omnidwa {

//! Where the supervisor's threat messages come from (paper II-D).
enum class ThreatSource {
  None,        //!< no threats
  Artificial,  //!< messages from outside (on_threats), e.g. the paper's ground-truth messages
  Tracker,     //!< clusters of the depth frames' non-static points, tracked (ThreatTracker)
};
const char* to_string(ThreatSource s);

//! The stack's configuration: the parts' own config structs. It holds no defaults of its own
//! beyond those of the parts; the cluster parameters have none and must be set when
//! threat_source is Tracker (the scenario's threats block has them).
struct AutonomyStackConfig {
  VehicleModel vehicle;
  PlannerConfig planner;
  EvasionParams evasion;
  SupervisorParams supervisor;
  bool unknown_obstacles = false;   //!< a depth camera feeds O_u, and the planner checks it
  UnknownObstacleParams unknown;
  ThreatSource threat_source = ThreatSource::None;
  double cluster_tolerance_m = 0.0; //!< Tracker: euclidean_clusters tolerance (no default here)
  int cluster_min_points = 0;       //!< Tracker: euclidean_clusters min_points (no default here)
  ThreatTrackerParams tracker;
  FacingParams facing;              //!< which O_u points the soft terms see (default: the paper)
  //! The recent depth frames the braking rule (planner.braking_rule) checks stopping points
  //! against; filled by on_depth_frame(t, DepthFrame) while the rule and O_u are on.
  ObservedSpaceParams observed;
  //! Stall recovery (issue 14, path_recovery.hpp; off by default): needs set_path_recovery().
  RecoveryParams recovery;
  //! Latency compensation and the odometry watchdog (issue 15, state_prediction.hpp).
  StatePredictionParams prediction;
};

class AutonomyStack {
 public:
  //! Uses `static_map` (not owned: it must outlive the stack). `seed` seeds the planner's
  //! random generator.
  AutonomyStack(AutonomyStackConfig config, LocalMap& static_map, std::uint64_t seed);
  //! Owns a LocalMap built from the static points.
  AutonomyStack(AutonomyStackConfig config, std::vector<Vec3> static_points_W, LocalMapParams map_params,
                std::uint64_t seed);
  ~AutonomyStack();
  AutonomyStack(const AutonomyStack&) = delete;
  AutonomyStack& operator=(const AutonomyStack&) = delete;

  //! The global path to follow (a copy is kept; an equal copy keeps the planner's progress,
  //! a path with another id() is a new path).
  void set_path(GlobalPath path);
  //! One depth frame: points in W, the camera's origin in W, stamp t_s [s]. Ignored unless
  //! config.unknown_obstacles.
  void on_depth_frame(double t_s, const std::vector<Vec3>& points_W, const Vec3& origin_W);
  //! One depth frame with its camera model and image (see the file comment). O_u and the
  //! tracker only when config.unknown_obstacles; the threat memory's check when it is on.
  void on_depth_frame(double t_s, const DepthFrame& frame);
  //! The current set of external threat messages (used when threat_source is Artificial).
  void on_threats(const std::vector<ThreatMessage>& threats);
  //! One planning cycle at t_s from the odometry (T_W_B, twist in B). The record is valid
  //! until the next plan(); its out.command is the body twist to apply. The caller may fill
  //! the fields only it knows (cross_track_m, clearance_m) before writing it to the log.
  CycleRecord& plan(double t_s, const VehicleState& odometry);
  //! The same with the odometry's own stamp t_odometry_s (<= t_s; the newest odometry the
  //! robot has): older than prediction.odometry_timeout_s, it is lost (file comment).
  CycleRecord& plan(double t_s, const VehicleState& odometry, double t_odometry_s);
  //! Whether the last plan() found the odometry lost (and, with Brake, commanded zero).
  bool odometry_lost() const { return odometry_lost_; }
  //! The disturbance estimate (prediction.disturbance).
  const DisturbanceObserver& disturbance_observer() const { return disturbance_; }
  //! The state the last plan() planned from (the odometry, or its prediction).
  const VehicleState& planned_state() const { return planned_state_; }

  const Supervisor& supervisor() const { return supervisor_; }
  //! The DWA's weights of both modes from the next plan() on (Planner::set_weights: every
  //! problem returned, nothing changed then).
  std::vector<std::string> set_weights(const CostWeights& standard, const CostWeights& agile) {
    return supervisor_.set_weights(standard, agile);
  }
  //! The planner's tilt-envelope reference (Planner::set_tilt_reference_B: world up should be
  //! at up_B in B, e.g. the fault-tolerant attitude after a detected rotor loss); false for a
  //! non-finite or zero vector. clear_tilt_reference: back to body z.
  bool set_tilt_reference_B(const Vec3& up_B) { return supervisor_.set_tilt_reference_B(up_B); }
  void clear_tilt_reference() { supervisor_.clear_tilt_reference(); }
  const UnknownObstacleMap& unknown_obstacles() const { return unknown_; }
  const ThreatTracker& tracker() const { return tracker_; }
  const LocalMap& static_map() const { return *map_; }
  const GlobalPath& path() const { return path_; }
  const AutonomyStackConfig& config() const { return config_; }
  //! Stall recovery (issue 14): the detour planner (not owned; must outlive the stack), used
  //! when config.recovery.enabled. After plan(), path() is the followed (maybe spliced) path.
  void set_path_recovery(PathRecovery* recovery) { path_recovery_ = recovery; }
  const StallRecovery& recovery() const { return recovery_; }
  const CycleRecord& last_cycle() const { return record_; }
  const ThreatMemory& threat_memory() const { return memory_; }
  const ObservedSpace& observed_space() const { return observed_; }
  //! The DWA's hard O_u set of the last cycle when the threat memory added a volume, else null.
  const DistanceQuery* planner_unknown_with_threats() const { return combined_.get(); }
  //! The relevant subset of the last cycle (facing Relevant), null when it was all of O_u.
  const DistanceQuery* unknown_costs() const { return last_costs_; }
  //! Problems of every part's config (supervisor: vehicle, planner, evasion, supervisor params;
  //! O_u; tracker; the cluster parameters when threat_source is Tracker). Empty when valid.
  std::vector<std::string> problems() const;

 private:
  AutonomyStackConfig config_;
  std::unique_ptr<LocalMap> owned_map_;
  LocalMap* map_ = nullptr;
  Supervisor supervisor_;
  UnknownObstacleMap unknown_;
  ThreatTracker tracker_;
  GlobalPath path_;
  Rng rng_;
  std::vector<ThreatMessage> external_threats_;
  std::vector<ThreatMessage> threats_;  // the set of the current cycle
  std::vector<Vec3> frame_unknown_;     // scratch: a frame's non-static points
  CycleRecord record_;
  void track_frame(double t_s, const std::vector<Vec3>& points_W, const Vec3& origin_W);
  // threat memory
  ThreatMemory memory_;
  std::vector<ThreatMessage> reported_;  // scratch: the source's set before the memory
  std::vector<Vec3> volume_;             // scratch: O_u + the threats' volume
  std::unique_ptr<KdTreeMap> combined_;
  BruteForceMap empty_{std::vector<Vec3>{}};  // the soft terms' set when O_u is off
  // braking rule
  ObservedSpace observed_;
  // facing rule
  RelevantObstacles relevant_;
  PathTracker facing_tracker_;
  std::uint64_t facing_path_id_ = 0;
  const DistanceQuery* last_costs_ = nullptr;
  // stall recovery (issue 14)
  StallRecovery recovery_;
  PathRecovery* path_recovery_ = nullptr;
  std::uint64_t mission_id_ = 0;
  // state prediction (issue 15)
  CommandHistory commands_;  // the commands planned (what the prediction assumes is flown)
  VehicleState planned_state_;
  // disturbance compensation (issue 15)
  DisturbanceObserver disturbance_;
  CommandHistory sent_;  // the commands sent (planned minus the compensation)
  bool odometry_lost_ = false;
};

}  // namespace omnidwa
