#pragma once
// The 6D-DWA planner (paper section II): one call of plan() is one planning cycle.
//   dynamic window -> sampler -> rollouts -> eq. 1 collision (O_obs, then O_u) ->
//   cost terms x weights (Standard | Agile, eq. 9) -> best twist + diagnostics.
// No files, YAML, ROS or simulator here: plain structs in, plain structs out.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "omnidwa/collision.hpp"
#include "omnidwa/cost_terms.hpp"
#include "omnidwa/planner_config.hpp"
#include "omnidwa/rollout_log.hpp"
#include "omnidwa/dynamic_window.hpp"
#include "omnidwa/global_path.hpp"
#include "omnidwa/sampler.hpp"
#include "omnidwa/vehicle.hpp"

namespace omnidwa {

class ObservedSpace;  // observed_space.hpp

struct VehicleState {
  Pose T_W_B;
  Twist twist_B;  //!< current body twist
};

//! What the planner sees of the world this cycle. Either pointer may be null.
struct Obstacles {
  const DistanceQuery* static_map = nullptr;  //!< O_obs (the local map)
  const DistanceQuery* unknown = nullptr;     //!< O_u (the hard constraint, eq. 1)
  //! The O_u points the soft terms (eqs. 7, 8, their bounds) and the Agile switch (eq. 9)
  //! see, when they differ from `unknown` (facing_rule.hpp; may be empty); null: `unknown`.
  const DistanceQuery* unknown_costs = nullptr;
  //! What the camera has observed to be free, for PlannerConfig::braking_rule (null = the
  //! rule is off even if configured). Pass it whenever unknown obstacles are enabled.
  const ObservedSpace* observed = nullptr;
};

enum class PlanStatus { Ok, NoFeasibleTrajectory, GoalReached, InvalidInput };
enum class PlannerMode { Standard, Agile };
const char* to_string(PlanStatus s);
const char* to_string(PlannerMode m);

struct PlanCounts {
  std::size_t sampled = 0;           //!< commands evaluated (N + 2)
  std::size_t rejected_static = 0;   //!< invalid against O_obs (eq. 1)
  std::size_t rejected_unknown = 0;  //!< valid against O_obs but invalid against O_u
  std::size_t feasible = 0;          //!< shown valid (and scored)
  std::size_t pruned = 0;            //!< dropped by the cost bound before their validity was known
  std::size_t evaluated = 0;         //!< commands evaluated before the deadline (= sampled without one)
                                     //!< = feasible + rejected_static + rejected_unknown
                                     //!<   + rejected_tilt + rejected_unobserved + pruned
  std::size_t rejected_tilt = 0;     //!< a pose beyond the tilt envelope (tested before eq. 1)
  std::size_t rejected_unobserved = 0;  //!< valid (eq. 1) but its stopping segment leaves observed free space
};

struct PlanResult {
  PlanStatus status = PlanStatus::InvalidInput;
  std::string message;            //!< why, for InvalidInput / NoFeasibleTrajectory
  Twist command;                  //!< body twist to apply (braking command if none feasible)
  PlannerMode mode = PlannerMode::Standard;
  PlanCounts counts;
  std::array<double, kCostTermCount> best_costs{};     //!< raw C of the best rollout
  std::array<double, kCostTermCount> best_weighted{};  //!< w * C of the best rollout
  double best_total = 0.0;        //!< J of the best rollout
  std::vector<Pose> best_rollout; //!< its K poses
  int best_index = -1;
  SampleStage best_stage = SampleStage::Current;
  DynamicWindow window;
  Waypoint local_goal;
  Vec3 lookahead_point = Vec3::Zero();
  double progress_m = 0.0;
  double cross_track_m = 0.0;
  double compute_time_s = 0.0;    //!< wall time of the cycle (diagnostic only)
  bool deadline_hit = false;      //!< the anytime budget ran out (config.deadline_s)
  //! PlannerConfig::margin_recovery acted this cycle: the start pose was inside the inflation
  //! margin, and eq. 1 used effective_inflation_m instead of the vehicle's inflation_m.
  bool margin_recovery = false;
  double effective_inflation_m = 0.0;  //!< the inflation eq. 1 used this cycle
};

//! Every rollout of the last cycle, when PlannerConfig::record_all_rollouts is on. Views
//! into the planner's buffers: valid until the next plan() call.
struct RolloutRecord {
  const TwistBatch* twists = nullptr;
  const RolloutBatch* rollouts = nullptr;
  std::span<const SampleStage> stages;
  std::span<const int> first_collision_static;   //!< -1 valid, else first colliding pose
  std::span<const int> first_collision_unknown;
  //! The safety constraint that rejected it: 0 none, 1 tilt envelope (tested before eq. 1, so
  //! its first_collision_* are -1), 2 braking rule.
  std::span<const std::uint8_t> rejected_constraint;
  std::span<const double> costs[kCostTermCount]; //!< raw; NaN for rejected rollouts
  std::span<const double> total;                 //!< J; +inf for rejected rollouts
};

//! The braking command of PlannerConfig::emergency_brake for this cycle's dynamic window.
Twist emergency_brake_command(const PlannerConfig& config, const DynamicWindow& window);

class Planner {
 public:
  Planner(VehicleModel vehicle, PlannerConfig config);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  //! One planning cycle. Never throws; checks its input and returns InvalidInput with a
  //! message (and a zero command) for non-finite or inconsistent input: the state, the path,
  //! and every obstacle point (finite, within kMaxObstacleCoordinate_m; O(N), no allocation). After the first call (or reserve()) it
  //! does not allocate unless the sample count grows or all rollouts are recorded.
  PlanResult plan(const VehicleState& state, const GlobalPath& path, const Obstacles& obstacles, Rng& rng);
  //! The same, writing into `out` and reusing its buffers: no allocation per cycle.
  void plan(const VehicleState& state, const GlobalPath& path, const Obstacles& obstacles, Rng& rng,
            PlanResult& out);

  //! Preallocates every per-cycle buffer.
  void reserve();
  //! Forgets the previous best command and the path progress.
  void reset();
  //! Replaces the weights of both modes (eq. 2) from the next plan() on (e.g. a ROS
  //! dynamic_reconfigure server). Returns every problem, naming the field and value (and
  //! changes nothing then); empty when set. Not during plan().
  std::vector<std::string> set_weights(const CostWeights& standard, const CostWeights& agile);
  //! A margin added to the vehicle's inflation for eq. 1 from the next cycle on (the wind
  //! margin of DisturbanceParams::margin_s); non-finite or negative counts as 0. With 0 the
  //! planner is exactly the vehicle's inflation's (no change, bit for bit).
  void set_extra_inflation(double margin_m);
  double extra_inflation() const { return extra_inflation_m_; }
  //! The tilt envelope's reference (issue 15, beyond the paper): from the next plan() on the
  //! envelope (tilt_max_*) measures the angle between world up and R_W_B up_B, the body
  //! direction that should point up, instead of body z. For a vehicle that must hold a tilted
  //! attitude (a detected rotor loss: sim's fault-tolerant attitude). up_B is normalised;
  //! false (nothing changed) when it is not finite or shorter than 1e-9. Not during plan().
  bool set_tilt_reference_B(const Vec3& up_B);
  //! Back to body z (the default; the planner is then what it was, bit for bit).
  void clear_tilt_reference() { tilt_reference_ = false, tilt_up_B_ = Vec3::UnitZ(); }
  //! The reference set by set_tilt_reference_B, or null (body z).
  const Vec3* tilt_reference_B() const { return tilt_reference_ ? &tilt_up_B_ : nullptr; }

  const VehicleModel& vehicle() const { return vehicle_; }
  const PlannerConfig& config() const { return config_; }
  //! Problems of the vehicle and config found at construction (plan() then returns
  //! InvalidInput); empty when usable.
  const std::vector<std::string>& problems() const { return problems_; }
  const PathTracker& tracker() const { return tracker_; }
  RolloutRecord last_rollouts() const;
  //! After plan(): the last cycle's chosen rollout, its k best others (lowest J among the
  //! rollouts scored in full: under pruning, a pruned one has no J and is never listed) and up
  //! to k rejected ones evenly spread over the rejected (rollout_log.hpp, docs/log.md). Empty
  //! when the cycle evaluated no rollouts (InvalidInput, GoalReached). Reads only: plan()'s
  //! results are the same with or without it. Reuses out's buffers.
  void log_rollouts(std::size_t k, RolloutLog& out) const;

 private:
  double extra_inflation_m_ = 0.0;
  struct Impl;
  VehicleModel vehicle_;
  PlannerConfig config_;
  std::vector<std::string> problems_;
  PathTracker tracker_;
  std::uint64_t path_id_ = 0;
  Twist previous_best_;
  bool tilt_reference_ = false;
  Vec3 tilt_up_B_ = Vec3::UnitZ();
  std::unique_ptr<Impl> impl_;
};

}  // namespace omnidwa
