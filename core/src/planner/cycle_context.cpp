#include "cycle_context.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>

namespace omnidwa::planner_detail {

namespace {
// finish_pruned sums J in two parts around eq. 1 (the EndPose and Rollout terms, then the
// EndPoseUnknown ones); that is eq. 2's CostTermId order only if the latter come last.
static_assert([] {
  bool unknown_seen = false;
  for (const auto& t : kCostTerms) {
    if (t.input == CostTermInput::EndPoseUnknown) unknown_seen = true;
    else if (unknown_seen) return false;
  }
  return true;
}(), "the EndPoseUnknown terms must be the last rows of kCostTerms");
constexpr std::size_t kClear = cost_term_index(CostTermId::Clear), kFace = cost_term_index(CostTermId::Face);
}  // namespace

struct ParallelArena::Impl {
  tbb::task_arena arena;
  explicit Impl(int threads) : arena(threads) {}
};

ParallelArena::ParallelArena(int threads) : impl_(std::make_unique<Impl>(std::max(1, threads))) {}
ParallelArena::~ParallelArena() = default;

void ParallelArena::parallel_for(std::size_t first, std::size_t last, std::size_t grain, RangeFn fn) {
  impl_->arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(first, last, grain),
                      [&](const tbb::blocked_range<std::size_t>& r) { fn(r.begin(), r.end()); });
  });
}

void SampleBuffers::resize(std::size_t n, std::size_t k) {
  twists.resize(n);
  stages.resize(n);
  rollouts.resize(n, k);
  hit_static.resize(n);
  hit_unknown.resize(n);
  for (auto& c : costs) c.resize(n);
  total.resize(n);
  feasible_idx.resize(n);
  feasible_count.resize(chunk_count(n));
  pruned_count.resize(chunk_count(n));
  pruned.resize(n);
  constraint.resize(n);
}

void CycleContext::sample_range(std::size_t first, std::size_t last) {
  if (streams)
    sample_twists_streams(config.sampler, window, twist_B, previous_best, stream_seed, s.stages, s.twists, first, last);
}

void CycleContext::build_path_grid() {
  if (!want_path_grid || cost.path_grid) return;
  // Rollout positions stay within |v| H of the vehicle (the body origin moves at |v_B|), and
  // every sampled |v_B| is at most the window's largest; outside the grid the exact loop is
  // used anyway.
  double vmax2 = 0.0;
  for (int d = 0; d < 3; ++d) vmax2 += std::max(window.lo[d] * window.lo[d], window.hi[d] * window.hi[d]);
  const double reach = std::sqrt(vmax2) * config.horizon_s + 0.05;
  path_grid.build(*path, cost.path_segment_first, cost.path_segment_last, T0.p_W, reach, config.path_grid_cell_m);
  cost.path_grid = &path_grid;
}

bool CycleContext::past_deadline() const {
  if (!(config.deadline_s > 0.0)) return false;
  const auto t_stop =
      t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(config.deadline_s));
  return std::chrono::steady_clock::now() >= t_stop;
}

std::size_t CycleContext::run_chunks(std::size_t first_chunk, RangeFn chunk) {
  const bool deadline = config.deadline_s > 0.0;
  if (config.threads > 1) {
    const std::size_t wave = static_cast<std::size_t>(config.threads);
    for (std::size_t c0 = first_chunk; c0 < chunks;) {
      if (c0 > 0 && past_deadline()) return c0;
      const std::size_t c1 = std::min(chunks, c0 + (deadline ? wave : chunks));
      arena.parallel_for(c0, c1, 1, chunk);
      c0 = c1;
    }
    return chunks;
  }
  for (std::size_t c = first_chunk; c < chunks; ++c) {
    if (c > 0 && past_deadline()) return c;
    chunk(c, c + 1);
  }
  return chunks;
}

void CycleContext::end_pose_terms(std::size_t i, double* cst) const {
  for (int t = 0; t < kCostTermCount; ++t) cst[t] = 0.0;
  for_each_cost_term([&](auto t) {
    if constexpr (kCostTerms[t].input == CostTermInput::EndPose)
      if (w[t] != 0.0) cst[t] = cost_term(kCostTerms[t].id, cost, s.rollouts, i);
  });
}

double CycleContext::finish_pruned(std::size_t i, double* cst, double bound, bool& was_pruned) {
  was_pruned = false;
  const Vec3 pS = s.rollouts.position(i, K - 1);
  const Quat qS = s.rollouts.orientation(i, K - 1);
  const Twist xi = s.twists.get(i);
  // Partial sum: each term's bound (kCostTerms[t].bound), in CostTermId order.
  auto partial = [&](const UnknownCostBounds* bounds) {
    double P = 0.0;
    for_each_cost_term([&](auto t) {
      if constexpr (kCostTerms[t].bound == CostTermBound::EndPose) {
        P += w[t] * cst[t];
      } else if constexpr (kCostTerms[t].bound == CostTermBound::UnknownSet) {
        P += bounds && w[t] != 0.0 ? w[t] * bounds->term_lower_bound(kCostTerms[t].id, pS, qS, cost.camera_axis_B) : 0.0;
      }
    });
    return P;
  };
  const double P = partial(unknown_bounds);
  auto prune = [&] {
    was_pruned = true;
    s.hit_static[i] = s.hit_unknown[i] = -1;
    s.constraint[i] = kNoConstraint;
    reject(i);
    return kInf;
  };
  if (beyond(P, bound)) return prune();
  // PlannerConfig::unknown_terms_first: the EndPoseUnknown terms now, exactly, and the partial
  // sum again with them in place of their bounds, before the rollout, C_path and eq. 1.
  const bool unknown_on = w[kClear] != 0.0 || w[kFace] != 0.0;
  if (unknown_first && unknown_on && cost.unknown) {
    if (unknown_fine_bounds && beyond(partial(unknown_fine_bounds), bound)) return prune();
    double cl, fa;
    cost_clear_face(pS, qS, cost, &cl, &fa);
    if (w[kClear] != 0.0) cst[kClear] = cl;
    if (w[kFace] != 0.0) cst[kFace] = fa;
    double Q = 0.0;
    for_each_cost_term([&](auto t) {
      if constexpr (kCostTerms[t].bound == CostTermBound::EndPose || kCostTerms[t].input == CostTermInput::EndPoseUnknown)
        Q += w[t] * cst[t];
    });
    if (beyond(Q, bound)) return prune();
  }
  compute_rollout(T0, xi, {pS, qS}, H, s.rollouts, i);
  for_each_cost_term([&](auto t) {
    if constexpr (kCostTerms[t].input == CostTermInput::Rollout)
      if (w[t] != 0.0) cst[t] = cost_term(kCostTerms[t].id, cost, s.rollouts, i);
  });
  double J = 0.0;  // eq. 2, summed in CostTermId order (the same sums as the plain path)
  for_each_cost_term([&](auto t) {
    if constexpr (kCostTerms[t].input != CostTermInput::EndPoseUnknown) J += w[t] * cst[t];
  });
  if (beyond(J, bound)) return prune();
  if (!check_validity(i)) {
    reject(i);
    return kInf;
  }
  // The EndPoseUnknown terms, fused in one pass over O_u (cost_clear_face), unless done above.
  if (unknown_on && !(unknown_first && cost.unknown)) {
    double cl, fa;
    cost_clear_face(pS, qS, cost, &cl, &fa);
    if (w[kClear] != 0.0) cst[kClear] = cl;
    if (w[kFace] != 0.0) cst[kFace] = fa;
  }
  for_each_cost_term([&](auto t) {
    if constexpr (kCostTerms[t].input == CostTermInput::EndPoseUnknown) J += w[t] * cst[t];
  });
  for (int t = 0; t < kCostTermCount; ++t) s.costs[t][i] = cst[t];
  s.total[i] = J;
  return J;
}

bool CycleContext::within_tilt(std::size_t i) const {
  const std::size_t j0 = s.rollouts.index(i, 0);
  const double* qx = s.rollouts.qx.data() + j0;
  const double* qy = s.rollouts.qy.data() + j0;
  if (tilt_ref) {  // measured from the reference direction up_B (Planner::set_tilt_reference_B)
    const double* qw = s.rollouts.qw.data() + j0;
    const double* qz = s.rollouts.qz.data() + j0;
    for (std::size_t k = 0; k < K; ++k)
      if (up_z(qw[k], qx[k], qy[k], qz[k], tilt_up_B) < tilt_floor_z) return false;
    if (tilt_recover && !(up_z(qw[K - 1], qx[K - 1], qy[K - 1], qz[K - 1], tilt_up_B) > tilt_start_z + kTiltRecoverEps))
      return false;
    return true;
  }
  for (std::size_t k = 0; k < K; ++k)
    if (1.0 - 2.0 * (qx[k] * qx[k] + qy[k] * qy[k]) < tilt_floor_z) return false;
  if (tilt_recover) {
    const double z_end = 1.0 - 2.0 * (qx[K - 1] * qx[K - 1] + qy[K - 1] * qy[K - 1]);
    if (!(z_end > tilt_start_z + kTiltRecoverEps)) return false;
  }
  return true;
}

bool CycleContext::stops_in_observed_space(std::size_t i) const {
  const Vec3 v_B(s.twists.v[0][i], s.twists.v[1][i], s.twists.v[2][i]);
  const double speed = v_B.norm();
  if (speed <= kHoverSpeed) return true;  // hover: nothing to stop from
  // Conservative deceleration: the smallest limit of the body axes the velocity has a
  // component on (the box limits would allow min_d a_d / |u_d| >= that).
  double a = kInf;
  for (int d = 0; d < 3; ++d)
    if (std::abs(v_B[d]) > 1e-9 * speed) a = std::min(a, brake_accel[static_cast<std::size_t>(d)]);
  const double dist = speed * speed / (2.0 * a) + speed * brake_latency_s;
  const Vec3 p_end = s.rollouts.position(i, K - 1);
  const Vec3 u_W = s.rollouts.orientation(i, K - 1) * (v_B / speed);  // end velocity direction in W
  const int m = std::clamp(static_cast<int>(std::ceil(dist / brake_spacing_m)), 1, kMaxBrakingPoints - 1);
  for (int j = 0; j <= m; ++j) {
    const Vec3 p = p_end + (dist * static_cast<double>(j) / static_cast<double>(m)) * u_W;
    // Within the vehicle's own reach of where it is now: space the body occupies (no obstacle
    // is there, and no camera on the body can observe it).
    if ((p - T0.p_W).squaredNorm() <= brake_margin_m * brake_margin_m) continue;
    if (!observed->observed_free(p, brake_margin_m)) return false;
  }
  return true;
}

Evaluation CycleContext::reduce_chunks(std::size_t done_chunks) {
  Evaluation e;
  e.best = n;
  e.deadline_hit = done_chunks < chunks;
  const std::size_t n_eval = std::min(n, done_chunks * kChunk);
  for (std::size_t i = n_eval; i < n; ++i) {  // not evaluated (deadline): neither valid nor rejected
    s.hit_static[i] = s.hit_unknown[i] = -1;
    s.constraint[i] = kNoConstraint;
    s.pruned[i] = 0;
    for (auto& cc : s.costs) cc[i] = kNaN;
    s.total[i] = kInf;
  }
  // Deterministic reduction: lowest J, ties to the lowest index.
  for (std::size_t c = 0; c < done_chunks; ++c)
    for (std::uint32_t j = 0; j < s.feasible_count[c]; ++j) {
      const std::uint32_t i = s.feasible_idx[c * kChunk + j];
      if (s.total[i] < e.best_J || (s.total[i] == e.best_J && i < e.best)) e.best_J = s.total[i], e.best = i;
    }
  e.counts.evaluated = n_eval;
  for (std::size_t i = 0; i < n_eval; ++i) {
    e.counts.rejected_static += s.hit_static[i] >= 0;
    e.counts.rejected_unknown += s.hit_unknown[i] >= 0;
    e.counts.rejected_tilt += s.constraint[i] == kTiltEnvelope;
    e.counts.rejected_unobserved += s.constraint[i] == kBrakingRule;
  }
  for (std::size_t c = 0; c < done_chunks; ++c) e.counts.pruned += s.pruned_count[c];
  e.counts.feasible = n_eval - e.counts.rejected_static - e.counts.rejected_unknown - e.counts.rejected_tilt -
                      e.counts.rejected_unobserved - e.counts.pruned;
  return e;
}

}  // namespace omnidwa::planner_detail
