#pragma once
// Stall recovery (issue 14, beyond the paper): when progress along the global path stops, a
// detour from the current pose to a point of the global path beyond the blockage, planned by a
// PathRecovery (the OMPL implementation is omnidwa::global's DetourPlanner; core never sees
// OMPL), is spliced in front of the rest of the global path and followed by the same 6D-DWA.
//
// StallRecovery is the state the AutonomyStack keeps (one call after each supervisor step):
//   trigger    while following (FollowPath, the DWA ran), the arc-length progress along the
//              followed path grew less than trigger_progress_m within trigger_time_s (the
//              cost-to-go, the remaining arc length, stopped falling), or the supervisor's own
//              stall detector fired;
//   attempts   attempt k = 0, 1, ... asks the PathRecovery for a detour with a rejoin point
//              rejoin_ahead_m * (k + 1) beyond the stall and a search box widened the same
//              way; a failed attempt goes on to k + 1 at once; a stall again within
//              same_place_m of the last stall (on the global path) starts at the next k;
//   blocked    when attempt max_attempts - 1 fails (or would be needed): the reasons of the
//              attempts are the Blocked transition's detail, and the supervisor brakes.
//   retreat  each update keeps the vehicle's pose when it moved kTrailSpacing from the last
//              kept one (about 2 retreat_max_m of them); a stall's requests carry them (a
//              re-plan's do not), so a PathRecovery that finds no way from the stalled pose
//              can back out first;
//   re-plan  with O_u on, a detour is flown only as far as the camera saw it free: when the
//              progress along it reaches that length (less 0.5 m, or half of it), it is planned
//              again from there (same stall, attempt 0; a failure keeps the current detour).
// The detour's waypoints start at the current position; the spliced path is the detour and
// the global path's waypoints beyond its rejoin arc length (a new GlobalPath, new id()).
#include <cstdint>
#include <string>
#include <vector>

#include "omnidwa/global_path.hpp"
#include "omnidwa/obstacle_map.hpp"
#include "omnidwa/observed_space.hpp"

namespace omnidwa {

struct SupervisorOutput;
struct Transition;
struct VehicleState;

//! The search of a detour (omnidwa::global's PlannerKind of the same names).
enum class DetourSearch { RrtConnect, BitStar, RrtStar, InformedRrtStar };

struct RecoveryParams {
  bool enabled = true;               //!< off: the paper (a stall ends the flight)
  //! RrtConnect: a feasible way found fast through clutter (then shortcut and smoothed);
  //! BitStar / RrtStar / InformedRrtStar: asymptotically optimal, slower to a first path.
  DetourSearch planner = DetourSearch::RrtConnect;
  double trigger_time_s = 4.0;       //!< recover if progress grew less than ...
  double trigger_progress_m = 0.15;  //!< ... this within trigger_time_s
  int max_attempts = 3;              //!< attempts (farther rejoin, wider search) before blocked
  double rejoin_ahead_m = 2.0;       //!< attempt k rejoins (k + 1) times this beyond the stall
  double search_margin_m = 1.5;      //!< attempt k searches (k + 1) times this around the way
  double same_place_m = 0.5;         //!< a stall this close to the last one escalates the attempt
  double time_budget_s = 3.0;        //!< wall-clock cap of one attempt's search
  int iterations = 3000;             //!< planner iterations of one attempt (deterministic stop)
  //! Unknown obstacles on: the detour is flown only as far as the camera saw it free; this much
  //! of it at least, or the attempt fails.
  double min_observed_m = 0.3;
  //! A detour keeps this much more than eq. 1's r_inf from O_u points (what the camera saw of an
  //! unknown obstacle is its near surface, and the DWA cuts corners towards its local goal).
  double unknown_margin_m = 0.25;
  //! ... reached from the margin the stalled pose has at this rate per metre travelled (< 1: a
  //! vehicle wedged in a corner can leave sideways).
  double unknown_margin_ramp_per_m = 0.3;
  //! ... after the stalled pose's margins held unchanged for this distance (a vehicle wedged
  //! between two obstacles gains clearance in no direction at first, only sliding along them).
  double margin_hold_m = 0.3;
  //! A stall from which no detour is found (a vehicle that crept into a pocket whose way out
  //! passes closer to obstacles than the detour's margins allow) retreats first along the poses
  //! it flew, up to this far back, to the first one clear of every margin, and searches from
  //! there. 0: off.
  double retreat_max_m = 3.0;
  std::vector<std::string> validate() const;
};

//! What the PathRecovery is asked (pointers valid during the call only).
struct RecoveryRequest {
  Pose T_W_B;                                  //!< the current pose
  const GlobalPath* path = nullptr;            //!< the global (mission) path
  double stalled_at_m = 0.0;                   //!< arc length of `path` where progress stopped
  int attempt = 0;                             //!< 0-based: farther and wider with each
  const DistanceQuery* static_map = nullptr;   //!< the whole static map (O_obs)
  const DistanceQuery* unknown = nullptr;      //!< the current O_u (null when off)
  const ObservedSpace* observed = nullptr;     //!< the recent frames (null when O_u is off)
  const RecoveryParams* params = nullptr;
  //! The poses the vehicle flew, oldest first, about kTrailSpacing apart (the current pose not
  //! included); null or empty: no retreat.
  const std::vector<Pose>* trail = nullptr;
};

struct RecoveryResult {
  bool ok = false;
  std::vector<Waypoint> detour;  //!< from the current position to the rejoin point
  double rejoin_arc_m = 0.0;     //!< arc length of the global path where the detour ends
  double observed_m = 0.0;       //!< unknown obstacles on: detour length seen free (else its length)
  std::string reason;            //!< why it failed (ok false), or a one-line summary
};

//! The detour planner the stack calls. Implementations: omnidwa::global::DetourPlanner.
class PathRecovery {
 public:
  virtual ~PathRecovery() = default;
  //! May take up to the request's time budget; must not throw (failures are a reason).
  virtual RecoveryResult plan_detour(const RecoveryRequest& request) = 0;
};

//! The stack's recovery state (see the file comment). Not thread-safe.
class StallRecovery {
 public:
  explicit StallRecovery(RecoveryParams params = {}) : params_(std::move(params)) {}
  //! A new mission path: forgets the detour, the attempts and blocked.
  void set_mission(const GlobalPath& mission);
  //! After the supervisor's step into `out`. Returns true when `followed` was replaced by a
  //! spliced path (a Detour transition is appended to out); sets blocked() when recovery gave up
  //! (the caller then stops the supervisor with blocked_reason()). No-op when disabled, when
  //! planner is null or after blocked.
  bool update(double t_s, const VehicleState& state, SupervisorOutput& out, PathRecovery* planner,
              const DistanceQuery* static_map, const DistanceQuery* unknown, const ObservedSpace* observed,
              GlobalPath& followed);
  bool blocked() const { return blocked_; }
  const std::string& blocked_reason() const { return blocked_reason_; }
  int detours() const { return detours_; }
  bool following_detour() const { return detour_active_; }
  const RecoveryParams& params() const { return params_; }
  //! The flown poses kept for a retreat (oldest first).
  const std::vector<Pose>& trail() const { return trail_; }
  static constexpr double kTrailSpacing = 0.1;  //!< m between kept poses

 private:
  void record_trail(const Pose& T_W_B);
  static constexpr double kNever = 1e300;
  double mission_arc(double followed_progress_m) const;
  //! A stall's attempt k (replan false: the request carries the trail) or a re-plan at the edge
  //! of the observed space (replan true: no trail, the detour progresses, never backwards).
  bool try_detour(double t_s, const VehicleState& state, SupervisorOutput& out, PathRecovery& planner,
                  const DistanceQuery* static_map, const DistanceQuery* unknown, const ObservedSpace* observed,
                  double s_stall, int k, bool replan, GlobalPath& followed, std::string* why);
  RecoveryParams params_;
  GlobalPath mission_;
  std::uint64_t followed_id_ = 0;
  bool detour_active_ = false;
  double detour_length_m_ = 0.0, rejoin_arc_m_ = 0.0, stall_arc_m_ = 0.0;
  double replan_at_m_ = kNever;  // followed-path arc at which a partly seen detour is re-planned
  bool ref_valid_ = false;
  double ref_progress_m_ = 0.0, ref_time_s_ = 0.0;
  bool last_stall_valid_ = false;
  double last_stall_arc_m_ = 0.0;
  int next_attempt_ = 0;
  int detours_ = 0;
  bool blocked_ = false;
  std::string blocked_reason_;
  std::vector<Pose> trail_;
  double trail_length_m_ = 0.0;
};

}  // namespace omnidwa
