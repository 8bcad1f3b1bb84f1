#pragma once
// The supervisor state machine (paper sections II-D and III-F): path following with the
// 6D-DWA (Standard / Agile weights as its sub-state, eq. 9) and the fast evasion pipeline,
// which pre-empts path following whenever a threat shows a collision risk (eq. 10-11).
//
//            threat at risk (evasion plan Evade)         another threat at risk: re-plan
//        +------------------------------------------+         +-----+
//        |                                          v         v     |
//   +--------------+   manoeuvre complete      +-----------------+  |
//   |  FollowPath  |<--------------------------|      Evade      |--+
//   |   sub-state  |<--------------------------|                 |
//   | Standard |   |   re-plan Aborted (brake) +-----------------+
//   | Agile (eq.9) |                              ^           ^
//   +--------------+                              |           |
//     |  ^    |  ^  \ all candidates blocked:     | threat    | threat
//     |  |    |  |   \ brake, stay (self-loop)    | at risk   | at risk
//     |  |    |  +-- new path ---- Stalled -------+           |
//     |  |    +----- no progress --->                         |
//     |  +---------- left goal ----- GoalReached -------------+
//     +------------- goal reached ------>
//
// Transitions, their reason (TransitionReason) and detail texts (numbers filled in):
//   FollowPath|GoalReached|Stalled -> Evade  ThreatAtRisk  "threat id=I: t_cpa T s <= T_max s,
//                                   d_miss D m < R m; evading along candidate K of N (A deg)"
//   Evade -> Evade        NewThreat  "new threat id=I: t_cpa ...; re-planned along candidate K
//                                     of N (A deg)"
//   Evade -> FollowPath   EvasionComplete "evasion complete after E s" | EvasionCompleteNoThreat
//                         "evasion complete: no threat at risk after E s" | EvasionAborted
//                         "evasion aborted: all N candidates blocked (threat id=I, ...)"
//   X -> X (no change)    EvasionAborted "evasion aborted: all N candidates blocked (threat id=I,
//                                         t_cpa T s)"
//   FollowPath -> GoalReached  GoalReached "goal reached: progress P m of L m"
//   GoalReached -> FollowPath  LeftGoal "left the goal tolerance (planner status S)"
//   FollowPath -> Stalled      Stalled "stalled: progress grew D m in T s (needs M m)"
//   Stalled -> FollowPath      NewPath "new path"
// The numbers a reader needs are also fields of Transition (threat_id, candidate, candidates,
// candidate_angle_deg), so nothing has to parse the detail text.
//
// One step() = one control cycle. Per step, in order:
//   1. Input check (finite time and state): on failure a zero twist, no transition, message.
//   2. CPA of every valid threat (invalid messages are counted and skipped); the most urgent
//      risky one is the smallest t_cpa (ties: smaller d_miss, then lower index).
//   3. Evade: a risky threat with a different id re-plans (Evade -> Evade, or -> FollowPath
//      with a brake if that plan is Aborted); otherwise the manoeuvre ends after duration_s
//      (or after evasion_min_duration_s once no threat is at risk) -> FollowPath, the
//      planner is reset (previous best and path progress: it samples fresh around the
//      current twist), and step 4 runs in the same step; else the evasion command.
//   4. Not Evade and a threat at risk: plan an evasion; Evade -> enter Evade (the plan is
//      chosen once, at entry); Aborted -> braking command (the dynamic-window command
//      closest to zero) this step, a self-transition with the reason, state unchanged.
//   5. Stalled: brake, until a new path arrives.
//   6. The DWA: its command; GoalReached when it says so; Stalled on no progress.
// Every transition carries a reason, a detail text and the time. Equal threat ids are the same threat.
//
// SupervisorParams::threat_memory (issue 13, on by default; off = the paper): every evasion is planned with
// EvasionConstraints (the braking after the manoeuvre always checked; the maps of the step
// overload's evasion_obstacles, which AutonomyStack sets to the whole static map and O_u), and
// the direction of the last evasion entered is kept while its threat id is in the threat set:
// an evasion planned for that threat again admits no candidate e with e . e_prev < -1e-9 (it
// may not undo the first; Aborted -> brake when no admissible candidate is free).
#include <cstdint>
#include <string>
#include <vector>

#include "omnidwa/blockage.hpp"
#include "omnidwa/evasion.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa/threat_memory.hpp"

namespace omnidwa {

enum class SupervisorState { FollowPath, Evade, GoalReached, Stalled };
const char* to_string(SupervisorState s);

struct SupervisorParams {
  double stall_time_s = 15.0;          //!< Stalled if progress grew less than ...
  double stall_progress_m = 0.1;       //!< ... this within stall_time_s
  //! An evasion may end before evasion_duration_s once no threat is at risk, but not before
  //! this. The default equals the default duration: the manoeuvre always runs in full.
  double evasion_min_duration_s = 1.0;
  //! The Evade command at elapsed time t is the manoeuvre velocity at t + this (one control
  //! period ahead, like the dynamic window's command reached within dt).
  double evasion_lookahead_s = 0.2;
  //! Threat memory (issue 13; threat_memory.hpp, docs/evasion.md "Threat memory"): the
  //! AutonomyStack keeps lost threats (predicted at constant velocity) and plans the DWA
  //! against their avoidance volume, evasion is checked against the whole static map with its
  //! braking, and here a second evasion of a threat still in the threat set may not undo the
  //! first (EvasionConstraints::keep_along_W). Off: the paper's supervisor, bit for bit.
  bool threat_memory = true;
  ThreatMemoryParams memory;  //!< used when threat_memory
  std::vector<std::string> validate() const;
};
//! The threat-memory fields' problems (validate() calls it), appended to p.


//! Why a transition happened (the log writes the name, see to_string).
enum class TransitionReason {
  ThreatAtRisk,             //!< a threat at risk: an evasion was planned and entered
  NewThreat,                //!< in Evade, a risky threat with another id: re-planned
  EvasionComplete,          //!< the manoeuvre ran its duration
  EvasionCompleteNoThreat,  //!< ended early: no threat at risk after the minimum duration
  EvasionAborted,           //!< every evasion candidate blocked: brake
  GoalReached,              //!< the planner reached the goal
  LeftGoal,                 //!< the planner left the goal tolerance again
  Stalled,                  //!< no path progress within the stall time
  NewPath,                  //!< a new path ended Stalled
  // issue 14 (stall recovery, path_recovery.hpp):
  Detour,                   //!< recovery spliced a detour into the path (no state change)
  Blocked,                  //!< recovery gave up: -> Stalled, brake (the goal is unreachable)
};
const char* to_string(TransitionReason r);

struct Transition {
  SupervisorState from = SupervisorState::FollowPath;
  SupervisorState to = SupervisorState::FollowPath;
  TransitionReason reason = TransitionReason::NewPath;
  std::string detail;         //!< human-readable text with the numbers (see the table above)
  double time_s = 0.0;
  int threat_id = -1;         //!< the threat's id (ThreatAtRisk, NewThreat, EvasionAborted), else -1
  int candidate = -1;         //!< 0-based index of the candidate flown (ThreatAtRisk, NewThreat), else -1
  int candidates = -1;        //!< candidate count (ThreatAtRisk, NewThreat: of the rotation set;
                              //!< EvasionAborted: evaluated), else -1
  double candidate_angle_deg = 0.0;  //!< rotation of the flown candidate [deg] (when candidate >= 0)
  //! Stalled, Blocked: where, and what the rejected samples hit since progress last grew
  //! (blockage.hpp); has_blockage false for every other reason.
  bool has_blockage = false;
  Blockage blockage;
};

struct SupervisorOutput {
  Twist command;                      //!< body twist to apply this cycle
  SupervisorState state = SupervisorState::FollowPath;  //!< state after this step
  PlannerMode mode = PlannerMode::Standard;  //!< DWA sub-state (of the last DWA cycle)
  bool planned = false;               //!< the DWA ran this step (plan is filled)
  PlanResult plan;
  bool evasion_evaluated = false;     //!< EvasionPlanner::plan ran this step (evasion is filled)
  EvasionPlan evasion;
  int threat_index = -1;              //!< index into threats of the threat evaluated
  std::size_t threats_at_risk = 0;
  std::size_t threats_invalid = 0;    //!< messages skipped by ThreatMessage::is_valid
  std::vector<Transition> transitions_this_step;
  std::string message;                //!< why, for invalid input
};

class Supervisor {
 public:
  Supervisor(VehicleModel vehicle, PlannerConfig planner_config, EvasionParams evasion_params,
             SupervisorParams params = {});

  //! One control cycle at time now_s. Never throws.
  SupervisorOutput step(double now_s, const VehicleState& state, const GlobalPath& path, const Obstacles& obstacles,
                        const std::vector<ThreatMessage>& threats, Rng& rng);
  //! The same into `out`, reusing its buffers.
  void step(double now_s, const VehicleState& state, const GlobalPath& path, const Obstacles& obstacles,
            const std::vector<ThreatMessage>& threats, Rng& rng, SupervisorOutput& out);
  //! The same with other maps for the evasion planner (its static_map and unknown; e.g. the
  //! whole static map, and O_u without the threats' avoidance volume) than for the DWA.
  void step(double now_s, const VehicleState& state, const GlobalPath& path, const Obstacles& obstacles,
            const Obstacles& evasion_obstacles, const std::vector<ThreatMessage>& threats, Rng& rng,
            SupervisorOutput& out);

  //! Back to FollowPath with a fresh planner; forgets any evasion and the stall clock.
  void reset();
  //! Stall recovery gave up (issue 14): -> Stalled with reason Blocked and `detail`, and the
  //! braking command into out (appends the transition with the blockage since progress last
  //! grew; out.state updated). Never throws.
  void block(double now_s, const VehicleState& state, std::string detail, SupervisorOutput& out);

  SupervisorState state() const { return state_; }
  //! The evasion being executed (status Evade while in Evade).
  const EvasionPlan& active_evasion() const { return active_; }
  const Planner& planner() const { return planner_; }
  //! Planner::set_weights (the DWA's weights of both modes).
  std::vector<std::string> set_weights(const CostWeights& standard, const CostWeights& agile) {
    return planner_.set_weights(standard, agile);
  }
  //! Planner::set_extra_inflation (the DWA's eq. 1; the evasion keeps the vehicle's).
  void set_extra_inflation(double margin_m) { planner_.set_extra_inflation(margin_m); }
  //! Planner::set_tilt_reference_B / clear_tilt_reference (issue 15: a detected rotor loss).
  bool set_tilt_reference_B(const Vec3& up_B) { return planner_.set_tilt_reference_B(up_B); }
  void clear_tilt_reference() { planner_.clear_tilt_reference(); }
  const EvasionPlanner& evasion_planner() const { return evasion_; }
  const SupervisorParams& params() const { return params_; }
  //! What blocked the vehicle since its path progress last grew (blockage.hpp), at p_W.
  Blockage blockage(const Vec3& p_W) const { return stall_window_.report(p_W); }
  //! Problems of the vehicle, planner config, evasion params and supervisor params.
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  Transition& transition(SupervisorOutput& out, SupervisorState to, TransitionReason reason, std::string detail,
                         double now_s);
  Twist brake(const VehicleState& s) const;

  Planner planner_;
  EvasionPlanner evasion_;
  SupervisorParams params_;
  std::vector<std::string> problems_;
  SupervisorState state_ = SupervisorState::FollowPath;
  EvasionPlan active_;
  double evade_start_s_ = 0.0;
  bool stall_ref_valid_ = false;
  BlockageWindow stall_window_;  // the DWA cycles since progress last grew
  double stall_ref_progress_m_ = 0.0;
  double stall_ref_time_s_ = 0.0;
  std::uint64_t path_id_ = 0;
  PlannerMode last_mode_ = PlannerMode::Standard;
  std::vector<CpaResult> cpa_;  // scratch, per threat
  // threat_memory: the last evasion entered (its threat and direction), while that threat is
  // in the threat set.
  bool last_evasion_valid_ = false;
  int last_evasion_threat_id_ = -1;
  Vec3 last_evasion_direction_W_ = Vec3::Zero();
};

}  // namespace omnidwa
