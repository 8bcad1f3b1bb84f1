#include "omnidwa/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "omnidwa/validation.hpp"
#include "planner/cycle_context.hpp"

namespace omnidwa {

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::Ok: return "ok";
    case PlanStatus::NoFeasibleTrajectory: return "no_feasible_trajectory";
    case PlanStatus::GoalReached: return "goal_reached";
    case PlanStatus::InvalidInput: return "invalid_input";
  }
  return "?";
}

const char* to_string(PlannerMode m) { return m == PlannerMode::Agile ? "agile" : "standard"; }

using planner_detail::BestFirstEvaluator;
using planner_detail::CycleContext;
using planner_detail::Evaluation;
using planner_detail::OnePassEvaluator;
using planner_detail::ParallelArena;
using planner_detail::PlainEvaluator;
using planner_detail::SampleBuffers;

namespace {

// Step 1's checks of the cycle's input: why it cannot be planned for, or empty.
// The first point of `q` that is not finite or is beyond kMaxObstacleCoordinate_m, as text; ""
// when all are fine. The library's backends refuse such points at construction; this guards a
// caller's own DistanceQuery (one NaN point makes a KD-tree miss real obstacles). O(N), no
// allocation unless it finds one.
std::string obstacle_problem(const DistanceQuery* q, const char* which) {
  if (q == nullptr) return {};
  const auto& pts = q->points();
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!all_finite(pts[i]) || pts[i].cwiseAbs().maxCoeff() > kMaxObstacleCoordinate_m)
      return std::string(which) + " point " + std::to_string(i) + " of " + std::to_string(pts.size()) +
             " is not finite or beyond 1e9 m: " + format_vec(pts[i]);
  return {};
}

std::string input_problem(const std::vector<std::string>& problems, const PlannerConfig& config,
                          const VehicleState& state, const GlobalPath& path, const Obstacles& obstacles) {
  if (!problems.empty()) return "invalid planner configuration: " + problems.front();
  if (!all_finite(state.T_W_B) || !all_finite(state.twist_B)) return "state is not finite";
  if (state.T_W_B.p_W.cwiseAbs().maxCoeff() > kMaxObstacleCoordinate_m) return "state position is beyond 1e9 m";
  for (const auto& [q, which] : {std::pair{obstacles.static_map, "static map"}, std::pair{obstacles.unknown, "unknown obstacles"},
                                 std::pair{obstacles.unknown_costs, "unknown obstacles (costs)"}})
    if (std::string why = obstacle_problem(q, which); !why.empty()) return why;
  const double qn = state.T_W_B.q_W_B.norm();
  if (std::abs(qn - 1.0) > config.max_quaternion_norm_error)
    return "state quaternion norm " + std::to_string(qn) + " is not 1";
  if (path.empty()) return "global path is empty";
  return {};
}

// eq. 9: Agile when O_u is non-empty (and, with a trigger radius, a point of it is that close).
// The O_u points the soft terms and eq. 9 see (Obstacles::unknown_costs, else unknown).
const DistanceQuery* cost_set(const Obstacles& obstacles) {
  return obstacles.unknown_costs ? obstacles.unknown_costs : obstacles.unknown;
}

PlannerMode select_mode(const PlannerConfig& config, const Obstacles& obstacles, const Vec3& p_W) {
  const DistanceQuery* costs = cost_set(obstacles);
  const bool has_unknown = costs && costs->size() > 0;
  bool agile = config.agile_mode_enabled && has_unknown;  // eq. 9: |O_u| > 0
  if (agile && config.agile_trigger_radius_m > 0.0)
    agile = costs->any_closer_than(p_W, config.agile_trigger_radius_m);
  return agile ? PlannerMode::Agile : PlannerMode::Standard;
}

// The lowest value of the terms a pruning partial sum skips can round to, weighted: its margin.
double prune_margin(const std::array<double, kCostTermCount>& w) {
  double margin = 0.0;
  for (std::size_t t = 0; t < kCostTerms.size(); ++t)
    if (kCostTerms[t].bound != CostTermBound::EndPose) margin += w[t] * kCostTerms[t].rounding_below_zero;
  return margin;
}

}  // namespace

struct Planner::Impl {
  CollisionChecker checker;
  CollisionChecker recovery_checker;  // margin_recovery: the checker with this cycle's inflation
  std::vector<std::unique_ptr<CostTerm>> terms;
  ParallelArena arena;
  SampleBuffers s;
  std::vector<SampleStage> stage_order;  // assign_stages(config), computed once
  PathDistanceGrid path_grid;
  PathSegmentBlocks path_blocks;
  UnknownCostBounds unknown_bounds;
  UnknownPointArrays unknown_arrays;  // PlannerConfig::unknown_linear_scan
  UnknownCostBounds fine_bounds;      // PlannerConfig::unknown_fine_bound_groups
  PlainEvaluator plain;
  OnePassEvaluator one_pass;
  BestFirstEvaluator best_first;
  bool recorded = false;
  // What log_rollouts reads of the last cycle: which evaluation ran (none: not evaluated), its
  // weights and its arg-min.
  enum class Ran { None, Chunked, BestFirst } ran = Ran::None;
  std::array<double, kCostTermCount> last_w{};
  std::size_t last_best = 0;
  const Vec3* tilt_reference = nullptr;  // Planner::set_tilt_reference_B (null: body z)

  Impl(const VehicleModel& v, const PlannerConfig& c)
      : checker(v, c.collision), recovery_checker(v, c.collision), terms(make_cost_terms()), arena(c.threads) {}

  // PlannerConfig::margin_recovery: the checker this cycle's eq. 1 test uses. Inside the
  // inflation margin (bare clearance d < inflation_m) it is the recovery checker with the
  // inflation max(0, d - kMarginRecoveryEps), so the start pose itself passes and a command
  // passes only if no pose comes closer than that.
  const CollisionChecker& cycle_checker(const PlannerConfig& config, const Obstacles& obstacles, const VehicleState& state,
                                        PlanResult& out) {
    out.margin_recovery = false;
    out.effective_inflation_m = checker.inflation();
    if (!config.margin_recovery) return checker;
    double d = std::numeric_limits<double>::infinity();
    if (obstacles.static_map) d = std::min(d, checker.bare_clearance(state.T_W_B, *obstacles.static_map));
    if (obstacles.unknown && config.unknown_as_hard_constraint)
      d = std::min(d, checker.bare_clearance(state.T_W_B, *obstacles.unknown));
    if (!(d < checker.inflation())) return checker;
    constexpr double kMarginRecoveryEps = 1e-3;
    recovery_checker.set_inflation(std::max(0.0, d - kMarginRecoveryEps));
    out.margin_recovery = true;
    out.effective_inflation_m = recovery_checker.inflation();
    return recovery_checker;
  }

  void resize(std::size_t n, std::size_t k) {
    s.resize(n, k);
    best_first.resize(n);
  }

  // Step 4: the N + 2 twists (with parallel streams: slots 0 and 1 now, the rest chunk by
  // chunk inside the evaluation). Returns the stream seed.
  std::uint64_t sample(const PlannerConfig& config, const DynamicWindow& window, const Twist& current,
                       const Twist& previous_best, Rng& rng) {
    if (!config.sampler.parallel_streams) {
      sample_twists(config.sampler, window, current, previous_best, rng, s.twists, s.stages);
      return 0;
    }
    const std::uint64_t seed = rng();  // one draw per cycle; every sample's stream derives from it
    s.stages.assign(stage_order.begin(), stage_order.end());
    sample_twists_streams(config.sampler, window, current, previous_best, seed, s.stages, s.twists, 0, 2);
    return seed;
  }

  // Step 5's context: the terms' targets, this mode's weights, the maps and their d0 bounds,
  // the C_path accelerators and the O_u bounds for pruning.
  CycleContext begin_cycle(const PlannerConfig& config, const VehicleModel& vehicle, const PathTracker& tracker,
                           const GlobalPath& path, const Obstacles& obstacles, const VehicleState& state,
                           PlanResult& out, std::chrono::steady_clock::time_point t0) {
    CycleContext c(config, cycle_checker(config, obstacles, state, out), terms, arena, s, path_grid);
    c.t0 = t0;
    c.window = out.window;
    c.twist_B = state.twist_B;
    c.T0 = state.T_W_B;
    c.H = config.horizon_s;
    c.n = static_cast<std::size_t>(config.sampler.samples) + 2;
    c.K = static_cast<std::size_t>(config.poses_per_rollout);
    c.chunks = planner_detail::chunk_count(c.n);
    c.streams = config.sampler.parallel_streams;
    c.path = &path;
    const bool has_unknown = obstacles.unknown && obstacles.unknown->size() > 0;
    CostContext& ctx = c.cost;
    ctx.p_goal_W = out.local_goal.p_W;
    ctx.q_goal_W = out.local_goal.q_W_B;
    ctx.p_look_W = out.lookahead_point;
    ctx.path = &path;
    if (path.segment_count() > 0) {
      ctx.path_segment_first = path.segment_at(tracker.progress_m() - config.path_window_behind_m);
      ctx.path_segment_last = path.segment_at(tracker.progress_m() + config.path_window_ahead_m) + 1;
    }
    const CostWeights& weights = out.mode == PlannerMode::Agile ? config.agile : config.standard;
    c.want_path_grid = path.segment_count() > 0 && config.path_grid_cell_m > 0.0 &&
                       (weights[CostTermId::Path] != 0.0 || config.record_all_rollouts);
    if (c.want_path_grid) {
      // Until (unless) the grid is built: the segment blocks, built here in O(window).
      path_blocks.build(path, ctx.path_segment_first, ctx.path_segment_last);
      ctx.path_blocks = &path_blocks;
    }
    ctx.camera_axis_B = vehicle.camera.optical_axis_B();
    const DistanceQuery* costs = cost_set(obstacles);  // the set the UnknownSet bounds are built from too
    ctx.unknown = costs && costs->size() > 0 ? costs : nullptr;
    if (config.unknown_linear_scan && ctx.unknown && ctx.unknown->size() > kSmallUnknownSet) {
      unknown_arrays.assign(ctx.unknown->points());  // allocates only when O_u grows
      ctx.unknown_arrays = &unknown_arrays;
    }
    c.unknown_first = config.unknown_terms_first;
    ctx.field_radius_m = config.field_radius_m;
    ctx.clearance_min_distance_m = config.clearance_min_distance_m;
    c.w = weights.as_array();

    c.stat = obstacles.static_map;
    c.unk = (has_unknown && config.unknown_as_hard_constraint) ? obstacles.unknown : nullptr;
    // A lower bound of the start position's clearance to each set (exact, or the distance
    // field's bound), once per cycle, for the whole-rollout bound
    // (CollisionOptions::rollout_bound_early_out): any lower bound keeps it conservative.
    if (config.collision.rollout_bound_early_out) {
      if (c.stat && c.stat->size() > 0) c.d0_static = c.stat->distance_lower_bound(c.T0.p_W);
      if (c.unk && c.unk->size() > 0) c.d0_unknown = c.unk->distance_lower_bound(c.T0.p_W);
    }
    // Lower bounds of the UnknownSet terms (eqs. 7 and 8) over this cycle's O_u, built once.
    bool unknown_terms_on = false;
    for (const auto& t : kCostTerms)
      if (t.bound == CostTermBound::UnknownSet && c.w[cost_term_index(t.id)] != 0.0) unknown_terms_on = true;
    if (unknown_terms_on && ctx.unknown && config.prune_by_cost_bound) {
      unknown_bounds.build(ctx.unknown->points(), ctx.field_radius_m, ctx.clearance_min_distance_m);
      c.unknown_bounds = &unknown_bounds;
      if (config.unknown_terms_first && config.unknown_fine_bound_groups > 0 && ctx.unknown->size() > kSmallUnknownSet)
        c.fine_bounds_storage = &fine_bounds;  // built by the evaluation once it pays (build_fine_bounds)
    }
    c.prune_margin = prune_margin(c.w);
    set_safety_constraints(config, vehicle, obstacles, state, out.mode, c);
    return c;
  }

  // Step 5's safety constraints (beyond the paper): this mode's tilt envelope and the braking rule.
  void set_safety_constraints(const PlannerConfig& config, const VehicleModel& vehicle, const Obstacles& obstacles,
                              const VehicleState& state, PlannerMode mode, CycleContext& c) const {
    const Vec3* tilt_up_B = tilt_reference;
    double tilt_max = mode == PlannerMode::Agile ? config.tilt_max_agile_rad : config.tilt_max_standard_rad;
    if (vehicle.limits.tilt_max_rad > 0.0 && (tilt_max <= 0.0 || vehicle.limits.tilt_max_rad < tilt_max))
      tilt_max = vehicle.limits.tilt_max_rad;  // the airframe's bound (vehicle file), when tighter
    if (tilt_max > 0.0) {
      const Quat& q = state.T_W_B.q_W_B;
      const double z_max = std::cos(tilt_max);
      c.tilt_on = true;
      c.tilt_ref = tilt_up_B != nullptr;
      if (c.tilt_ref) c.tilt_up_B = *tilt_up_B;
      c.tilt_start_z = c.tilt_ref ? CycleContext::up_z(q.w(), q.x(), q.y(), q.z(), c.tilt_up_B)
                                  : 1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y());
      c.tilt_recover = c.tilt_start_z < z_max;
      c.tilt_floor_z = std::min(z_max, c.tilt_start_z);
    }
    if (config.braking_rule && obstacles.observed) {
      c.observed = obstacles.observed;
      c.brake_margin_m = c.checker.reach_radius();
      c.brake_spacing_m = std::max(0.01, 0.5 * c.brake_margin_m);
      c.brake_latency_s = config.braking_latency_s;
      for (std::size_t d = 0; d < 3; ++d) c.brake_accel[d] = vehicle.limits.acceleration_max[d];
    }
  }

  // Step 5: the evaluation this configuration asks for.
  Evaluation evaluate(CycleContext& c) {
    const PlannerConfig& config = c.config;
    const bool prune = config.prune_by_cost_bound && !config.record_all_rollouts;
    ran = prune && config.best_first ? Ran::BestFirst : Ran::Chunked;
    last_w = c.w;
    if (prune && config.best_first) return best_first.run(c);
    if (prune) return one_pass.run(c);
    return plain.run(c);
  }

  // Step 6: the arg-min's command, costs and rollout (or the braking command).
  void write_result(const CycleContext& c, const Evaluation& e, PlanResult& out) {
    if (e.best == c.n) {
      out.status = PlanStatus::NoFeasibleTrajectory;
      out.message = out.deadline_hit ? "deadline hit before a collision-free command was found; braking"
                                     : "no sampled command is collision-free; braking";
      out.command = emergency_brake_command(c.config, c.window);
      return;
    }
    const std::size_t best = e.best;
    out.status = PlanStatus::Ok;
    out.best_index = static_cast<int>(best);
    out.best_stage = s.stages[best];
    out.command = s.twists.get(best);
    out.best_total = e.best_J;
    // Terms skipped for weight 0 are scored for the best rollout alone, for diagnostics.
    const std::uint32_t best_u = static_cast<std::uint32_t>(best);
    for (const auto& term : terms) {
      const int t = static_cast<int>(term->id());
      if (c.w[t] == 0.0) term->score(c.cost, s.rollouts, std::span<const std::uint32_t>(&best_u, 1), s.costs[t]);
    }
    for (int t = 0; t < kCostTermCount; ++t) {
      out.best_costs[t] = s.costs[t][best];
      out.best_weighted[t] = c.w[t] * s.costs[t][best];
    }
    out.best_rollout.resize(c.K);
    for (std::size_t k = 0; k < c.K; ++k) out.best_rollout[k] = s.rollouts.pose(best, k);
  }
};

Planner::Planner(VehicleModel vehicle, PlannerConfig config)
    : vehicle_(std::move(vehicle)), config_(std::move(config)) {
  problems_ = vehicle_.validate();
  for (auto& e : config_.validate()) problems_.push_back(std::move(e));
  impl_ = std::make_unique<Impl>(vehicle_, config_);
  if (problems_.empty()) assign_stages(config_.sampler, impl_->stage_order);
}

Planner::~Planner() = default;

Twist emergency_brake_command(const PlannerConfig& config, const DynamicWindow& window) {
  return config.emergency_brake == EmergencyBrake::Stop ? Twist{} : window.closest_to_zero();
}

void Planner::reserve() {
  if (!problems_.empty()) return;
  impl_->resize(static_cast<std::size_t>(config_.sampler.samples) + 2,
                static_cast<std::size_t>(config_.poses_per_rollout));
}

void Planner::reset() {
  previous_best_ = Twist{};
  path_id_ = 0;
  tracker_ = PathTracker{};
}

void Planner::set_extra_inflation(double margin_m) {
  const double m = std::isfinite(margin_m) && margin_m > 0.0 ? margin_m : 0.0;
  if (m == extra_inflation_m_) return;
  extra_inflation_m_ = m;
  impl_->checker.set_inflation(vehicle_.inflation_m + m);
}

std::vector<std::string> Planner::set_weights(const CostWeights& standard, const CostWeights& agile) {
  std::vector<std::string> p = standard.validate("planner.weights.standard");
  for (auto& e : agile.validate("planner.weights.agile")) p.push_back(std::move(e));
  if (p.empty()) {
    config_.standard = standard;
    config_.agile = agile;
  }
  return p;
}

bool Planner::set_tilt_reference_B(const Vec3& up_B) {
  const double n = up_B.norm();
  if (!std::isfinite(n) || !(n >= 1e-9)) return false;
  tilt_up_B_ = up_B / n;
  tilt_reference_ = true;
  return true;
}

PlanResult Planner::plan(const VehicleState& state, const GlobalPath& path, const Obstacles& obstacles, Rng& rng) {
  PlanResult r;
  plan(state, path, obstacles, rng, r);
  return r;
}

void Planner::plan(const VehicleState& state_in, const GlobalPath& path, const Obstacles& obstacles, Rng& rng,
                   PlanResult& out) {
  const auto t0 = std::chrono::steady_clock::now();
  auto finish = [&] { out.compute_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  out.message.clear();
  out.counts = {};
  out.best_index = -1;
  out.best_costs.fill(0.0);
  out.best_weighted.fill(0.0);
  out.best_total = 0.0;
  out.best_rollout.clear();
  out.command = Twist{};
  out.deadline_hit = false;
  out.margin_recovery = false;
  out.effective_inflation_m = vehicle_.inflation_m + extra_inflation_m_;
  Impl& m = *impl_;
  m.recorded = false;
  m.ran = Impl::Ran::None;

  // 1. Input checks.
  if (std::string why = input_problem(problems_, config_, state_in, path, obstacles); !why.empty()) {
    out.status = PlanStatus::InvalidInput;
    out.message = std::move(why);
    out.command = Twist{};
    return finish();
  }
  VehicleState state = state_in;
  state.T_W_B.q_W_B.normalize();

  // 2. Path tracking: progress, local goal and look-ahead point on the global path.
  if (path.id() != path_id_) {
    tracker_ = PathTracker(&path, config_.path);
    path_id_ = path.id();
    previous_best_ = Twist{};
  }
  tracker_.rebind(&path);
  tracker_.update(state.T_W_B.p_W);
  out.progress_m = tracker_.progress_m();
  out.cross_track_m = tracker_.cross_track_m();
  out.local_goal = tracker_.local_goal();
  out.lookahead_point = tracker_.lookahead_point();

  // 3. Dynamic window and mode (eq. 9).
  out.window = compute_dynamic_window(state.twist_B, vehicle_.limits, config_.period_s);
  out.mode = select_mode(config_, obstacles, state.T_W_B.p_W);
  if (tracker_.goal_reached(state.T_W_B)) {
    out.status = PlanStatus::GoalReached;
    out.command = out.window.closest_to_zero();
    previous_best_ = out.command;
    return finish();
  }

  // 4. Sampling.
  const std::size_t n = static_cast<std::size_t>(config_.sampler.samples) + 2;
  m.resize(n, static_cast<std::size_t>(config_.poses_per_rollout));
  m.s.rollouts.horizon_s = config_.horizon_s;
  const std::uint64_t stream_seed = m.sample(config_, out.window, state.twist_B, previous_best_, rng);

  // 5. Evaluation: eq. 1 and eq. 2 over the samples (plain, one-pass or best-first).
  m.tilt_reference = tilt_reference_B();
  CycleContext c = m.begin_cycle(config_, vehicle_, tracker_, path, obstacles, state, out, t0);
  c.previous_best = previous_best_;
  c.stream_seed = stream_seed;
  const Evaluation e = m.evaluate(c);
  out.counts = e.counts;
  out.counts.sampled = n;
  out.deadline_hit = e.deadline_hit;
  m.recorded = config_.record_all_rollouts;
  m.last_best = e.best;

  // 6. Arg-min and result.
  m.write_result(c, e, out);
  previous_best_ = out.command;
  finish();
}

void Planner::log_rollouts(std::size_t k, RolloutLog& out) const {
  const Impl& m = *impl_;
  if (m.ran == Impl::Ran::None) {
    out.clear();
    return;
  }
  planner_detail::LogSelectionInput in;
  in.n = static_cast<std::size_t>(config_.sampler.samples) + 2;
  in.all_samples = m.ran == Impl::Ran::Chunked;
  if (!in.all_samples) in.evaluated = m.best_first.fully_evaluated();
  in.best = m.last_best;
  in.w = m.last_w;
  in.all_terms_scored = config_.record_all_rollouts;
  in.poses = static_cast<std::size_t>(config_.poses_per_rollout);
  in.horizon_s = config_.horizon_s;
  planner_detail::select_logged_rollouts(m.s, in, k, out);
}

RolloutRecord Planner::last_rollouts() const {
  RolloutRecord r;
  if (!impl_->recorded) return r;
  const auto& m = impl_->s;
  r.twists = &m.twists;
  r.rollouts = &m.rollouts;
  r.stages = m.stages;
  r.first_collision_static = m.hit_static;
  r.first_collision_unknown = m.hit_unknown;
  r.rejected_constraint = m.constraint;
  for (int t = 0; t < kCostTermCount; ++t) r.costs[t] = m.costs[t];
  r.total = m.total;
  return r;
}

}  // namespace omnidwa
