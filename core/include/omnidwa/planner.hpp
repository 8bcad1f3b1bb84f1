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
#include "omnidwa/dynamic_window.hpp"
#include "omnidwa/global_path.hpp"
#include "omnidwa/sampler.hpp"
#include "omnidwa/vehicle.hpp"

namespace omnidwa {

struct PlannerConfig {
  double period_s = 0.2;       //!< planning period = dynamic-window dt (5 Hz, paper)
  double horizon_s = 1.0;      //!< rollout horizon H
  int poses_per_rollout = 10;  //!< K evenly spaced poses per rollout
  SamplerConfig sampler;
  CostWeights standard = CostWeights::standard_baseline();
  CostWeights agile = CostWeights::agile_default();
  bool agile_mode_enabled = true;         //!< eq. 9; off = always Standard weights
  //! Beyond the paper: Agile only while an O_u point lies within this distance of the vehicle
  //! (0 = the paper's rule, any |O_u| > 0). Lets the vehicle return to Standard weights (and
  //! so to its path orientation) once the obstacle is behind it, however long O_u remembers it.
  double agile_trigger_radius_m = 0.0;
  bool unknown_as_hard_constraint = true; //!< O_u points also invalidate rollouts (eq. 1)
  double field_radius_m = 2.0;            //!< r_field of eq. 7
  double clearance_min_distance_m = 0.05; //!< eq. 7 guard
  double path_window_behind_m = 0.5;      //!< C_path segment window around the progress point
  double path_window_ahead_m = 3.0;
  //! Cell of the C_path accelerator grid (path_distance.hpp; same costs bit for bit);
  //! 0 = the plain per-segment loop.
  double path_grid_cell_m = 0.1;
  PathTrackingParams path;
  //! Both early-outs on (same answers as the paper's per-sphere test, far fewer queries).
  CollisionOptions collision{.bounding_sphere_early_out = true, .rollout_bound_early_out = true};
  //! Branch and bound over the cost (beyond the paper; same command bit for bit): a sample
  //! whose partial J (the terms computed so far, summed in eq. 2's order) already exceeds the
  //! best J found so far in its chunk (seeded with the current and previous-best commands and chunk 0's best) cannot
  //! win, because every skipped term is >= 0 (C_face >= -1e-15, covered by a margin); it is
  //! dropped before its remaining terms, its full rollout and its collision test. Pruned samples
  //! are counted in PlanCounts::pruned and get no costs. Off when record_all_rollouts is on.
  bool prune_by_cost_bound = true;
  //! With prune_by_cost_bound (beyond the paper; same command bit for bit): two passes instead
  //! of one. Pass 1 computes for every sample its end pose and a lower bound L of J (C_goal,
  //! C_look exact; C_head and C_clear bounded below without acos or O_u scans). Pass 2 takes
  //! the samples in ascending L, in batches of a fixed size schedule, and evaluates each in full
  //! (rollout, C_path, eq. 1, eqs. 7-8) unless L already exceeds the best J found in earlier
  //! batches; once the smallest remaining L exceeds it, every remaining sample is pruned. The
  //! batches do not depend on the thread count, so neither do the command or the counts.
  //! false = the one-pass chunked pruning (each chunk prunes against its own running best).
  bool best_first = true;
  int threads = 1;                 //!< evaluation threads (results identical for any count)
  //! Anytime budget [s] for evaluating rollouts (0 = none): when it runs out the planner stops
  //! and returns the best rollout found so far (PlanResult::deadline_hit, counts.evaluated).
  //! The sampler interleaves its stages, so every prefix is a fair sample. Results then depend
  //! on the machine's speed (not deterministic).
  double deadline_s = 0.0;
  bool record_all_rollouts = false;  //!< keep every rollout's costs for visualisation
  double max_quaternion_norm_error = 1e-3;  //!< state quaternion must have |norm - 1| <= this
  std::vector<std::string> validate() const;
  //! This configuration with every speed-up that the paper does not have turned off (per-sphere
  //! eq. 1 queries, the plain C_path loop, no cost-bound pruning): the faithful reference the
  //! benchmarks and exactness tests compare against. Same decisions as the original.
  PlannerConfig paper_faithful() const;
};

struct VehicleState {
  Pose T_W_B;
  Twist twist_B;  //!< current body twist
};

//! What the planner sees of the world this cycle. Either pointer may be null.
struct Obstacles {
  const DistanceQuery* static_map = nullptr;  //!< O_obs (the local map)
  const DistanceQuery* unknown = nullptr;     //!< O_u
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
                                     //!< = feasible + rejected_static + rejected_unknown + pruned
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
};

//! Every rollout of the last cycle, when PlannerConfig::record_all_rollouts is on. Views
//! into the planner's buffers: valid until the next plan() call.
struct RolloutRecord {
  const TwistBatch* twists = nullptr;
  const RolloutBatch* rollouts = nullptr;
  std::span<const SampleStage> stages;
  std::span<const int> first_collision_static;   //!< -1 valid, else first colliding pose
  std::span<const int> first_collision_unknown;
  std::span<const double> costs[kCostTermCount]; //!< raw; NaN for rejected rollouts
  std::span<const double> total;                 //!< J; +inf for rejected rollouts
};

class Planner {
 public:
  Planner(VehicleModel vehicle, PlannerConfig config);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  //! One planning cycle. Never throws; checks its input and returns InvalidInput with a
  //! message for non-finite or inconsistent input. After the first call (or reserve()) it
  //! does not allocate unless the sample count grows or all rollouts are recorded.
  PlanResult plan(const VehicleState& state, const GlobalPath& path, const Obstacles& obstacles, Rng& rng);
  //! The same, writing into `out` and reusing its buffers: no allocation per cycle.
  void plan(const VehicleState& state, const GlobalPath& path, const Obstacles& obstacles, Rng& rng,
            PlanResult& out);

  //! Preallocates every per-cycle buffer.
  void reserve();
  //! Forgets the previous best command and the path progress.
  void reset();

  const VehicleModel& vehicle() const { return vehicle_; }
  const PlannerConfig& config() const { return config_; }
  //! Problems of the vehicle and config found at construction (plan() then returns
  //! InvalidInput); empty when usable.
  const std::vector<std::string>& problems() const { return problems_; }
  const PathTracker& tracker() const { return tracker_; }
  RolloutRecord last_rollouts() const;

 private:
  struct Impl;
  VehicleModel vehicle_;
  PlannerConfig config_;
  std::vector<std::string> problems_;
  PathTracker tracker_;
  std::uint64_t path_id_ = 0;
  Twist previous_best_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omnidwa
