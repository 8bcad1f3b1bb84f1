#include "omnidwa/planner.hpp"

#include "omnidwa/cost_bounds.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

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

namespace {
// Rollouts are evaluated in fixed chunks so the work split never depends on the thread
// count (each rollout's result depends only on its own inputs anyway).
constexpr std::size_t kChunk = 256;
constexpr std::size_t kFirstBatch = 8;  // best-first: the size of pass 2's first batch
constexpr std::uint32_t kSortKept = 64;  // best-first: survivor lists up to this long are sorted
}  // namespace

struct Planner::Impl {
  CollisionChecker checker;
  std::vector<std::unique_ptr<CostTerm>> terms;
  tbb::task_arena arena;
  TwistBatch twists;
  std::vector<SampleStage> stages;
  RolloutBatch rollouts;
  std::vector<int> hit_static, hit_unknown;
  std::vector<double> costs[kCostTermCount];
  std::vector<double> total;
  std::vector<std::uint32_t> feasible_idx;   // per chunk, written at the chunk's offset
  std::vector<std::uint32_t> feasible_count; // per chunk
  std::vector<std::uint32_t> pruned_count;   // per chunk
  std::vector<std::uint8_t> pruned;          // per sample
  std::vector<SampleStage> stage_order;      // assign_stages(config), computed once
  std::vector<double> lower;                 // best-first pass 1: lower bound of J per sample
  EndPoses ends;                             // best-first pass 1: end poses, contiguous
  std::vector<std::uint32_t> heap;           // best-first pass 2: samples not yet decided
  std::vector<std::uint32_t> batch;          // best-first pass 2: the batch in evaluation
  std::vector<std::uint32_t> top;            // best-first: per chunk, its kFirstBatch smallest (L, index)
  std::vector<std::uint32_t> top_count;      // per chunk
  std::vector<std::uint8_t> sorted;          // per chunk: its survivor list is sorted by (L, index)
  std::vector<std::uint8_t> taken;           // best-first: in the first batch (cleared after)
  PathDistanceGrid path_grid;
  PathSegmentBlocks path_blocks;
  UnknownCostBounds unknown_bounds;
  bool recorded = false;

  Impl(const VehicleModel& v, const PlannerConfig& c)
      : checker(v, c.collision), terms(make_cost_terms()), arena(std::max(1, c.threads)) {}

  void resize(std::size_t n, std::size_t k) {
    twists.resize(n);
    stages.resize(n);
    rollouts.resize(n, k);
    hit_static.resize(n);
    hit_unknown.resize(n);
    for (auto& c : costs) c.resize(n);
    total.resize(n);
    feasible_idx.resize(n);
    feasible_count.resize((n + kChunk - 1) / kChunk);
    pruned_count.resize((n + kChunk - 1) / kChunk);
    pruned.resize(n);
    lower.resize(n);
    ends.resize(n);
    top.resize(((n + kChunk - 1) / kChunk) * kFirstBatch);
    top_count.resize((n + kChunk - 1) / kChunk);
    sorted.resize((n + kChunk - 1) / kChunk);
    taken.resize(n, 0);
    heap.reserve(n);
    batch.reserve(n);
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
  impl_->recorded = false;

  auto invalid = [&](const std::string& why) {
    out.status = PlanStatus::InvalidInput;
    out.message = why;
    out.command = Twist{};
    finish();
  };
  if (!problems_.empty()) return invalid("invalid planner configuration: " + problems_.front());
  if (!all_finite(state_in.T_W_B) || !all_finite(state_in.twist_B)) return invalid("state is not finite");
  const double qn = state_in.T_W_B.q_W_B.norm();
  if (std::abs(qn - 1.0) > config_.max_quaternion_norm_error)
    return invalid("state quaternion norm " + std::to_string(qn) + " is not 1");
  if (path.empty()) return invalid("global path is empty");

  VehicleState state = state_in;
  state.T_W_B.q_W_B.normalize();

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

  const DynamicWindow window = compute_dynamic_window(state.twist_B, vehicle_.limits, config_.period_s);
  out.window = window;
  const bool has_unknown = obstacles.unknown && obstacles.unknown->size() > 0;
  bool agile = config_.agile_mode_enabled && has_unknown;  // eq. 9: |O_u| > 0
  if (agile && config_.agile_trigger_radius_m > 0.0)
    agile = obstacles.unknown->any_closer_than(state.T_W_B.p_W, config_.agile_trigger_radius_m);
  out.mode = agile ? PlannerMode::Agile : PlannerMode::Standard;

  if (tracker_.goal_reached(state.T_W_B)) {
    out.status = PlanStatus::GoalReached;
    out.command = window.closest_to_zero();
    previous_best_ = out.command;
    return finish();
  }

  Impl& m = *impl_;
  const std::size_t n = static_cast<std::size_t>(config_.sampler.samples) + 2;
  const std::size_t K = static_cast<std::size_t>(config_.poses_per_rollout);
  m.resize(n, K);
  m.rollouts.horizon_s = config_.horizon_s;
  const bool streams = config_.sampler.parallel_streams;
  std::uint64_t stream_seed = 0;
  if (streams) {
    stream_seed = rng();  // one draw per cycle; every sample's stream derives from it
    m.stages.assign(m.stage_order.begin(), m.stage_order.end());
    sample_twists_streams(config_.sampler, window, state.twist_B, previous_best_, stream_seed, m.stages, m.twists, 0, 2);
  } else {
    sample_twists(config_.sampler, window, state.twist_B, previous_best_, rng, m.twists, m.stages);
  }

  CostContext ctx;
  ctx.p_goal_W = out.local_goal.p_W;
  ctx.q_goal_W = out.local_goal.q_W_B;
  ctx.p_look_W = out.lookahead_point;
  ctx.path = &path;
  if (path.segment_count() > 0) {
    ctx.path_segment_first = path.segment_at(tracker_.progress_m() - config_.path_window_behind_m);
    ctx.path_segment_last = path.segment_at(tracker_.progress_m() + config_.path_window_ahead_m) + 1;
  }
  const bool want_path_grid =
      path.segment_count() > 0 && config_.path_grid_cell_m > 0.0 &&
      ((out.mode == PlannerMode::Agile ? config_.agile.path : config_.standard.path) != 0.0 || config_.record_all_rollouts);
  if (want_path_grid) {
    // Until (unless) the grid is built: the segment blocks, built here in O(window).
    m.path_blocks.build(path, ctx.path_segment_first, ctx.path_segment_last);
    ctx.path_blocks = &m.path_blocks;
  }
  auto build_path_grid = [&] {
    if (!want_path_grid || ctx.path_grid) return;
    // Rollout positions stay within |v| H of the vehicle (the body origin moves at |v_B|), and
    // every sampled |v_B| is at most the window's largest; outside the grid the exact loop is
    // used anyway.
    double vmax2 = 0.0;
    for (int d = 0; d < 3; ++d) vmax2 += std::max(window.lo[d] * window.lo[d], window.hi[d] * window.hi[d]);
    const double reach = std::sqrt(vmax2) * config_.horizon_s + 0.05;
    m.path_grid.build(path, ctx.path_segment_first, ctx.path_segment_last, state.T_W_B.p_W, reach, config_.path_grid_cell_m);
    ctx.path_grid = &m.path_grid;
  };
  ctx.camera_axis_B = vehicle_.camera.optical_axis_B();
  ctx.unknown = has_unknown ? obstacles.unknown : nullptr;
  ctx.field_radius_m = config_.field_radius_m;
  ctx.clearance_min_distance_m = config_.clearance_min_distance_m;
  const auto w = (out.mode == PlannerMode::Agile ? config_.agile : config_.standard).as_array();

  const DistanceQuery* stat = obstacles.static_map;
  const DistanceQuery* unk = (has_unknown && config_.unknown_as_hard_constraint) ? obstacles.unknown : nullptr;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double H = config_.horizon_s;
  const Pose& T0 = state.T_W_B;

  // A lower bound of the start position's clearance to each set (exact, or the distance
  // field's bound), once per cycle, for the whole-rollout bound
  // (CollisionOptions::rollout_bound_early_out): any lower bound keeps it conservative.
  double d0_static = 0.0, d0_unknown = 0.0;
  if (config_.collision.rollout_bound_early_out) {
    if (stat && stat->size() > 0) d0_static = stat->distance_lower_bound(T0.p_W);
    if (unk && unk->size() > 0) d0_unknown = unk->distance_lower_bound(T0.p_W);
  }
  auto speed = [&](std::size_t i) {
    const double vx = m.twists.v[0][i], vy = m.twists.v[1][i], vz = m.twists.v[2][i];
    return std::sqrt(vx * vx + vy * vy + vz * vz);
  };
  // eq. 1 against O_obs, then O_u: first colliding pose or -1.
  auto first_hit = [&](std::size_t i, const DistanceQuery* map, double d0) {
    if (!map || map->size() == 0) return -1;
    if (m.checker.rollout_clear_by_bound(d0, speed(i), H)) return -1;
    return m.checker.first_collision(m.rollouts, i, *map);
  };
  auto reject = [&](std::size_t i) {
    for (auto& cc : m.costs) cc[i] = nan;
    m.total[i] = inf;
  };

  // Plain evaluation of a chunk: every rollout, then every term over the valid ones (also the
  // record_all_rollouts path).
  auto eval_chunk_plain = [&](std::size_t c) {
    const std::size_t first = c * kChunk, last = std::min(n, first + kChunk);
    if (streams) sample_twists_streams(config_.sampler, window, state.twist_B, previous_best_, stream_seed, m.stages, m.twists, std::max<std::size_t>(first, 2), last);
    compute_rollouts(T0, m.twists, H, m.rollouts, first, last);
    std::uint32_t nf = 0;
    for (std::size_t i = first; i < last; ++i) {
      m.pruned[i] = 0;
      m.hit_static[i] = first_hit(i, stat, d0_static);                              // eq. 1, O_obs
      m.hit_unknown[i] = m.hit_static[i] < 0 ? first_hit(i, unk, d0_unknown) : -1;  // eq. 1, O_u
      if (m.hit_static[i] < 0 && m.hit_unknown[i] < 0) m.feasible_idx[first + nf++] = static_cast<std::uint32_t>(i);
      else reject(i);
    }
    m.feasible_count[c] = nf;
    m.pruned_count[c] = 0;
    const std::span<const std::uint32_t> idx(m.feasible_idx.data() + first, nf);
    for (const auto& term : m.terms) {
      const int t = static_cast<int>(term->id());
      if (w[t] == 0.0 && !config_.record_all_rollouts) {
        for (auto i : idx) m.costs[t][i] = 0.0;  // weight 0: not evaluated, contributes 0
        continue;
      }
      term->score(ctx, m.rollouts, idx, m.costs[t]);
    }
    for (auto i : idx) {
      double J = 0.0;  // eq. 2, summed in CostTermId order
      for (int t = 0; t < kCostTermCount; ++t) J += w[t] * m.costs[t][i];
      m.total[i] = J;
    }
  };

  // Branch-and-bound evaluation of one sample (PlannerConfig::prune_by_cost_bound): the same
  // values as eval_chunk_plain for every sample it does not prune. Returns J (+inf if invalid
  // or pruned).
  constexpr int kGoal = 0, kPath = 1, kHead = 2, kLook = 3, kClear = 4, kFace = 5;
  // Pruned only if the partial sum exceeds the bound by more than the rounding of the skipped
  // terms can explain (C_face >= -1e-15; every other skipped term >= 0).
  auto beyond = [&](double partial, double bound) {
    return partial > bound + 1e-12 * (1.0 + std::abs(bound)) + w[kFace] * 1e-15;
  };
  // Lower bounds of eqs. 7 and 8 over this cycle's O_u (cost_bounds.hpp), built once.
  const bool clear_face_bounds = (w[kClear] != 0.0 || w[kFace] != 0.0) && ctx.unknown && config_.prune_by_cost_bound;
  if (clear_face_bounds) m.unknown_bounds.build(ctx.unknown->points(), ctx.field_radius_m, ctx.clearance_min_distance_m);
  auto clear_lower_bound = [&](const Vec3& pS) {
    return clear_face_bounds && w[kClear] != 0.0 ? w[kClear] * m.unknown_bounds.clear_lower_bound(pS) : 0.0;
  };
  auto face_lower_bound = [&](const Vec3& pS, const Quat& qS) {
    return clear_face_bounds && w[kFace] != 0.0 ? w[kFace] * m.unknown_bounds.face_lower_bound(pS, qS * ctx.camera_axis_B) : 0.0;
  };
  // The rest of a sample's evaluation once its end pose (slot K-1) and cst[kGoal], cst[kHead],
  // cst[kLook] are known: J, or +inf if pruned against `bound` or invalid (eq. 1).
  auto finish_pruned = [&](std::size_t i, double* cst, double bound, bool& was_pruned) {
    was_pruned = false;
    const Vec3 pS = m.rollouts.position(i, K - 1);
    const Quat qS = m.rollouts.orientation(i, K - 1);
    const Twist xi = m.twists.get(i);
    double P = 0.0;
    P += w[kGoal] * cst[kGoal];
    P += w[kHead] * cst[kHead];
    P += w[kLook] * cst[kLook];
    P += clear_lower_bound(pS);
    P += face_lower_bound(pS, qS);
    auto prune = [&] {
      was_pruned = true;
      m.hit_static[i] = m.hit_unknown[i] = -1;
      reject(i);
      return inf;
    };
    if (beyond(P, bound)) return prune();
    compute_rollout(T0, xi, {pS, qS}, H, m.rollouts, i);
    if (w[kPath] != 0.0) cst[kPath] = cost_path(ctx, m.rollouts, i);
    double J = 0.0;  // eq. 2, summed in CostTermId order (the same sums as the plain path)
    for (int t = kGoal; t <= kLook; ++t) J += w[t] * cst[t];
    if (beyond(J, bound)) return prune();
    m.hit_static[i] = first_hit(i, stat, d0_static);                              // eq. 1, O_obs
    m.hit_unknown[i] = m.hit_static[i] < 0 ? first_hit(i, unk, d0_unknown) : -1;  // eq. 1, O_u
    if (m.hit_static[i] >= 0 || m.hit_unknown[i] >= 0) {
      reject(i);
      return inf;
    }
    if (w[kClear] != 0.0 || w[kFace] != 0.0) {
      double cl, fa;
      cost_clear_face(pS, qS, ctx, &cl, &fa);
      if (w[kClear] != 0.0) cst[kClear] = cl;
      if (w[kFace] != 0.0) cst[kFace] = fa;
    }
    J += w[kClear] * cst[kClear];
    J += w[kFace] * cst[kFace];
    for (int t = 0; t < kCostTermCount; ++t) m.costs[t][i] = cst[t];
    m.total[i] = J;
    return J;
  };
  // cst[kGoal], cst[kHead], cst[kLook] (exact) of sample i, whose end pose is in slot K-1.
  auto end_pose_terms = [&](std::size_t i, double* cst) {
    const Vec3 pS = m.rollouts.position(i, K - 1);
    const Quat qS = m.rollouts.orientation(i, K - 1);
    for (int t = 0; t < kCostTermCount; ++t) cst[t] = 0.0;
    if (w[kGoal] != 0.0) cst[kGoal] = cost_goal(pS, ctx.p_goal_W);
    if (w[kHead] != 0.0) cst[kHead] = cost_head(qS, ctx.q_goal_W);
    if (w[kLook] != 0.0) cst[kLook] = cost_look(pS, qS, ctx.camera_axis_B, ctx.p_look_W);
  };
  // One-pass pruning: the end pose must already be in slot K-1 (compute_end_poses).
  auto eval_one_pruned = [&](std::size_t i, double bound, bool& was_pruned) {
    double cst[kCostTermCount];
    end_pose_terms(i, cst);
    return finish_pruned(i, cst, bound, was_pruned);
  };
  const bool prune = config_.prune_by_cost_bound && !config_.record_all_rollouts;
  const bool best_first = prune && config_.best_first;
  // Best-first evaluates few rollouts in full: the C_path grid (same costs bit for bit) is built
  // only once that count passes kPathGridAfter, where it starts to pay for its build.
  constexpr std::size_t kPathGridAfter = 256;
  if (!best_first) build_path_grid();
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  const bool deadline = config_.deadline_s > 0.0;
  const auto t_stop = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(config_.deadline_s));
  auto past_deadline = [&] { return deadline && std::chrono::steady_clock::now() >= t_stop; };
  // Runs chunk(c) for c in [first_chunk, chunks) and returns the number of chunks done (all of
  // them unless the deadline ran out). Parallel: one wave of `threads` chunks at a time with a
  // deadline (the wave in flight finishes, no further wave starts), else all at once.
  auto run_chunks = [&](std::size_t first_chunk, auto&& chunk) {
    if (config_.threads > 1) {
      const std::size_t wave = static_cast<std::size_t>(config_.threads);
      for (std::size_t c0 = first_chunk; c0 < chunks;) {
        if (c0 > 0 && past_deadline()) return c0;
        const std::size_t c1 = std::min(chunks, c0 + (deadline ? wave : chunks));
        m.arena.execute([&] {
          tbb::parallel_for(tbb::blocked_range<std::size_t>(c0, c1, 1), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t c = r.begin(); c != r.end(); ++c) chunk(c);
          });
        });
        c0 = c1;
      }
      return chunks;
    }
    for (std::size_t c = first_chunk; c < chunks; ++c) {
      if (c > 0 && past_deadline()) return c;
      chunk(c);
    }
    return chunks;
  };
  std::size_t best = n;
  double best_J = inf;
  out.counts.sampled = n;

  if (best_first) {
    // Pass 1 (PlannerConfig::best_first): every sample's end pose and lower bound L of J
    // (compute_end_poses, cost_lower_bounds: vectorised over the chunk). Slots 0 and 1 (current
    // and previous-best commands) are evaluated in full first; their best J is the seed bound,
    // and a sample whose L exceeds it is pruned at once (pass 2's bound is at most the seed).
    // The survivors are kept per chunk (sorted by (L, index) when short).
    LowerBoundContext lbc;
    for (int t = 0; t < kCostTermCount; ++t) lbc.w[t] = w[t];
    lbc.p_goal_W = ctx.p_goal_W;
    lbc.q_goal_W = ctx.q_goal_W;
    lbc.p_look_W = ctx.p_look_W;
    lbc.camera_axis_B = ctx.camera_axis_B;
    lbc.unknown = clear_face_bounds ? &m.unknown_bounds : nullptr;
    auto finish_one = [&](std::uint32_t i, double bound) {
      // Pass 1 kept the end pose in m.ends only (contiguous); the rollout slot K-1 gets it now.
      const std::size_t e = m.rollouts.index(i, K - 1);
      m.rollouts.px[e] = m.ends.px[i], m.rollouts.py[e] = m.ends.py[i], m.rollouts.pz[e] = m.ends.pz[i];
      m.rollouts.qw[e] = m.ends.qw[i], m.rollouts.qx[e] = m.ends.qx[i], m.rollouts.qy[e] = m.ends.qy[i];
      m.rollouts.qz[e] = m.ends.qz[i];
      double cst[kCostTermCount];
      end_pose_terms(i, cst);
      bool was_pruned;
      finish_pruned(i, cst, bound, was_pruned);
      m.pruned[i] = was_pruned;
    };
    std::size_t decided = 0;
    auto tally = [&](std::uint32_t i) {
      out.counts.pruned += m.pruned[i];
      out.counts.rejected_static += m.hit_static[i] >= 0;
      out.counts.rejected_unknown += m.hit_unknown[i] >= 0;
      if (m.total[i] < best_J || (m.total[i] == best_J && m.total[i] < inf && i < best)) best_J = m.total[i], best = i;
      ++decided;
    };
    compute_end_poses(T0, m.twists, H, 0, std::min<std::size_t>(2, n), &m.ends, nullptr);
    for (std::uint32_t i = 0; i < std::min<std::size_t>(2, n); ++i) {
      finish_one(i, inf);
      tally(i);
    }
    const double seed = best_J;
    const double* L = m.lower.data();
    auto smaller = [L](std::uint32_t a, std::uint32_t b) { return L[a] < L[b] || (L[a] == L[b] && a < b); };
    auto bound_chunk = [&](std::size_t c) {
      const std::size_t first = std::max<std::size_t>(c * kChunk, 2), last = std::min(n, c * kChunk + kChunk);
      if (streams) sample_twists_streams(config_.sampler, window, state.twist_B, previous_best_, stream_seed, m.stages, m.twists, first, last);
      compute_end_poses(T0, m.twists, H, first, last, &m.ends, nullptr);
      cost_lower_bounds(lbc, m.ends, first, last, m.lower.data());
      std::uint32_t kept = 0;
      for (std::size_t i = first; i < last; ++i)
        if (!beyond(m.lower[i], seed)) m.feasible_idx[c * kChunk + kept++] = static_cast<std::uint32_t>(i);
      m.feasible_count[c] = kept;
      // The chunk's kFirstBatch survivors with the smallest (L, index), for pass 2's first batch;
      // a short survivor list is sorted whole, so the filter after the first batch can stop at
      // its first sample beyond the bound.
      std::uint32_t* top = m.top.data() + c * kFirstBatch;
      std::uint32_t nt = 0;
      std::uint32_t* kept_begin = m.feasible_idx.data() + c * kChunk;
      m.sorted[c] = kept <= kSortKept;
      if (m.sorted[c]) {
        std::sort(kept_begin, kept_begin + kept, smaller);
        nt = std::min<std::uint32_t>(kept, kFirstBatch);
        std::copy(kept_begin, kept_begin + nt, top);
      } else {
        for (std::uint32_t j = 0; j < kept; ++j) {
          const std::uint32_t i = kept_begin[j];
          if (nt == kFirstBatch && !smaller(i, top[nt - 1])) continue;
          std::uint32_t k = nt < kFirstBatch ? nt++ : nt - 1;
          for (; k > 0 && smaller(i, top[k - 1]); --k) top[k] = top[k - 1];
          top[k] = i;
        }
      }
      m.top_count[c] = nt;
    };
    const std::size_t done_chunks = run_chunks(0, bound_chunk);
    const std::size_t n_bound = std::min(n, done_chunks * kChunk);
    out.deadline_hit = n_bound < n;
    // Pass 2: batches of 8, 16, ... 512 survivors with the smallest (L, index), each sample
    // evaluated in full against the best J of the earlier batches. The first batch comes from
    // the chunks' own smallest 8 (the 8 smallest overall are among them); the rest from a
    // min-heap of the survivors still within the bound after it.
    std::size_t full = 0;  // samples of pass 2 so far
    auto run_batch = [&](const std::vector<std::uint32_t>& batch) {
      full += batch.size();
      if (full > kPathGridAfter) build_path_grid();
      const double bound = best_J;
      if (config_.threads > 1 && batch.size() >= 4 * kFirstBatch) {
        m.arena.execute([&] {
          tbb::parallel_for(tbb::blocked_range<std::size_t>(0, batch.size(), 4), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t j = r.begin(); j != r.end(); ++j) finish_one(batch[j], bound);
          });
        });
      } else {
        for (const std::uint32_t i : batch) finish_one(i, bound);
      }
      for (const std::uint32_t i : batch) tally(i);
    };
    std::size_t survivors = 0;
    auto& batch = m.batch;
    batch.clear();
    for (std::size_t c = 0; c < done_chunks; ++c) {
      survivors += m.feasible_count[c];
      batch.insert(batch.end(), m.top.begin() + static_cast<std::ptrdiff_t>(c * kFirstBatch),
                   m.top.begin() + static_cast<std::ptrdiff_t>(c * kFirstBatch + m.top_count[c]));
    }
    const std::size_t pass1_pruned = (n_bound > 2 ? n_bound - 2 : 0) - survivors;
    out.counts.pruned += pass1_pruned;
    decided += pass1_pruned;
    const std::size_t first_batch = std::min(kFirstBatch, batch.size());
    std::partial_sort(batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(first_batch), batch.end(), smaller);
    batch.resize(first_batch);
    run_batch(batch);
    for (const std::uint32_t i : batch) m.taken[i] = 1;
    auto& heap = m.heap;
    heap.clear();
    std::size_t late_pruned = 0;
    for (std::size_t c = 0; c < done_chunks; ++c)
      for (std::uint32_t j = 0; j < m.feasible_count[c]; ++j) {
        const std::uint32_t i = m.feasible_idx[c * kChunk + j];
        if (m.taken[i]) m.taken[i] = 0;
        else if (!beyond(L[i], best_J)) heap.push_back(i);
        else if (m.sorted[c]) {
          // Sorted: every later sample of the chunk is beyond too (none of them is taken: the
          // taken ones are the chunk's first, at most kFirstBatch, and precede any beyond one).
          late_pruned += m.feasible_count[c] - j;
          break;
        } else ++late_pruned;
      }
    out.counts.pruned += late_pruned;
    decided += late_pruned;
    auto after = [&](std::uint32_t a, std::uint32_t b) { return smaller(b, a); };
    std::make_heap(heap.begin(), heap.end(), after);
    std::size_t batch_size = 2 * kFirstBatch;
    bool stopped = false;
    while (!heap.empty()) {
      if (past_deadline()) {  // the first batch always runs, as pass 1 does one chunk
        stopped = true;
        out.deadline_hit = true;
        break;
      }
      batch.clear();
      while (!heap.empty() && batch.size() < batch_size && !beyond(L[heap.front()], best_J)) {
        std::pop_heap(heap.begin(), heap.end(), after);
        batch.push_back(heap.back());
        heap.pop_back();
      }
      if (batch.empty()) break;  // the smallest remaining L exceeds the best J: all pruned
      run_batch(batch);
      batch_size = std::min<std::size_t>(2 * batch_size, 512);
    }
    // Samples left in the heap: pruned (their L exceeds best J), or undecided at a deadline.
    // No per-sample array is written for pruned samples: those arrays are only read when every
    // rollout is recorded, which turns pruning off.
    if (!stopped) {
      out.counts.pruned += heap.size();
      decided += heap.size();
    }
    out.counts.evaluated = decided;
    out.counts.feasible = decided - out.counts.rejected_static - out.counts.rejected_unknown - out.counts.pruned;
  } else {
    // The bound every chunk starts from: the better of the current and previous-best commands
    // (slots 0 and 1, evaluated in full first), so it is the same for any thread count.
    double seed_bound = inf;
    if (prune) {
      bool dummy;
      compute_end_poses(T0, m.twists, H, 0, std::min<std::size_t>(2, n), nullptr, &m.rollouts);
      for (std::size_t i = 0; i < std::min<std::size_t>(2, n); ++i) seed_bound = std::min(seed_bound, eval_one_pruned(i, inf, dummy));
    }
    auto eval_chunk_pruned = [&](std::size_t c) {
      const std::size_t first = c * kChunk, last = std::min(n, first + kChunk);
      if (streams) sample_twists_streams(config_.sampler, window, state.twist_B, previous_best_, stream_seed, m.stages, m.twists, std::max<std::size_t>(first, 2), last);
      if (last > 2) compute_end_poses(T0, m.twists, H, std::max<std::size_t>(first, 2), last, nullptr, &m.rollouts);
      std::uint32_t nf = 0, np = 0;
      double bound = seed_bound;
      for (std::size_t i = first; i < last; ++i) {
        double J;
        bool was_pruned = false;
        if (i < 2) J = m.total[i];  // evaluated for the seed bound
        else J = eval_one_pruned(i, bound, was_pruned);
        m.pruned[i] = was_pruned;
        np += was_pruned;
        if (J < inf) {
          m.feasible_idx[first + nf++] = static_cast<std::uint32_t>(i);
          bound = std::min(bound, J);
        }
      }
      m.feasible_count[c] = nf;
      m.pruned_count[c] = np;
    };
    auto eval_chunk = [&](std::size_t c) { prune ? eval_chunk_pruned(c) : eval_chunk_plain(c); };

    // With pruning, chunk 0 runs first and alone, and its best J tightens the bound every later
    // chunk starts from (the same for any thread count: chunk 0's result does not depend on it).
    std::size_t first_chunk = 0;
    if (prune && chunks > 1) {
      eval_chunk(0);
      for (std::uint32_t j = 0; j < m.feasible_count[0]; ++j) seed_bound = std::min(seed_bound, m.total[m.feasible_idx[j]]);
      first_chunk = 1;
    }
    const std::size_t done_chunks = run_chunks(first_chunk, eval_chunk);
    out.deadline_hit = done_chunks < chunks;
    const std::size_t n_eval = std::min(n, done_chunks * kChunk);
    for (std::size_t i = n_eval; i < n; ++i) {  // not evaluated (deadline): neither valid nor rejected
      m.hit_static[i] = m.hit_unknown[i] = -1;
      m.pruned[i] = 0;
      for (auto& cc : m.costs) cc[i] = nan;
      m.total[i] = inf;
    }

    // Deterministic reduction: lowest J, ties to the lowest index.
    for (std::size_t c = 0; c < done_chunks; ++c)
      for (std::uint32_t j = 0; j < m.feasible_count[c]; ++j) {
        const std::uint32_t i = m.feasible_idx[c * kChunk + j];
        if (m.total[i] < best_J || (m.total[i] == best_J && i < best)) best_J = m.total[i], best = i;
      }
    out.counts.evaluated = n_eval;
    for (std::size_t i = 0; i < n_eval; ++i) {
      out.counts.rejected_static += m.hit_static[i] >= 0;
      out.counts.rejected_unknown += m.hit_unknown[i] >= 0;
    }
    for (std::size_t c = 0; c < done_chunks; ++c) out.counts.pruned += m.pruned_count[c];
    out.counts.feasible = n_eval - out.counts.rejected_static - out.counts.rejected_unknown - out.counts.pruned;
  }
  m.recorded = config_.record_all_rollouts;

  if (best == n) {
    out.status = PlanStatus::NoFeasibleTrajectory;
    out.message = out.deadline_hit ? "deadline hit before a collision-free command was found; braking"
                                   : "no sampled command is collision-free; braking";
    out.command = window.closest_to_zero();
    previous_best_ = out.command;
    return finish();
  }
  out.status = PlanStatus::Ok;
  out.best_index = static_cast<int>(best);
  out.best_stage = m.stages[best];
  out.command = m.twists.get(best);
  out.best_total = best_J;
  // Terms skipped for weight 0 are scored for the best rollout alone, for diagnostics.
  const std::uint32_t best_u = static_cast<std::uint32_t>(best);
  for (const auto& term : m.terms)
    if (w[static_cast<int>(term->id())] == 0.0) term->score(ctx, m.rollouts, std::span<const std::uint32_t>(&best_u, 1), m.costs[static_cast<int>(term->id())]);
  for (int t = 0; t < kCostTermCount; ++t) {
    out.best_costs[t] = m.costs[t][best];
    out.best_weighted[t] = w[t] * m.costs[t][best];
  }
  out.best_rollout.resize(K);
  for (std::size_t k = 0; k < K; ++k) out.best_rollout[k] = m.rollouts.pose(best, k);
  previous_best_ = out.command;
  finish();
}

RolloutRecord Planner::last_rollouts() const {
  RolloutRecord r;
  if (!impl_->recorded) return r;
  const auto& m = *impl_;
  r.twists = &m.twists;
  r.rollouts = &m.rollouts;
  r.stages = m.stages;
  r.first_collision_static = m.hit_static;
  r.first_collision_unknown = m.hit_unknown;
  for (int t = 0; t < kCostTermCount; ++t) r.costs[t] = m.costs[t];
  r.total = m.total;
  return r;
}

}  // namespace omnidwa
