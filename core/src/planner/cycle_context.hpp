#pragma once
// Private to the planner (core/src/planner*): what the evaluations of one planning cycle share.
// Planner::plan() fills a CycleContext (window, CostContext, weights, maps, d0 bounds, the
// sampled twists and their rollouts) and hands it to one evaluation: PlainEvaluator (every
// rollout in full; also record_all_rollouts), OnePassEvaluator (chunked branch and bound) or
// BestFirstEvaluator (lower bounds first, then the most promising samples in full). Each
// returns an Evaluation (arg-min of eq. 2 and the counts); the per-sample results are in
// SampleBuffers.
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <type_traits>
#include <vector>

#include "omnidwa/collision.hpp"
#include "omnidwa/cost_bounds.hpp"
#include "omnidwa/cost_terms.hpp"
#include "omnidwa/observed_space.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa/rollout_log.hpp"

namespace omnidwa::planner_detail {

// Rollouts are evaluated in fixed chunks so the work split never depends on the thread
// count (each rollout's result depends only on its own inputs anyway).
inline constexpr std::size_t kChunk = 256;
inline constexpr std::size_t chunk_count(std::size_t n) { return (n + kChunk - 1) / kChunk; }

//! A non-owning reference to a callable void(std::size_t begin, std::size_t end) (no allocation).
class RangeFn {
 public:
  template <class F>
    requires(!std::is_same_v<F, RangeFn> && !std::is_same_v<F, const RangeFn>)
  RangeFn(F& f)  // NOLINT: implicit, like a function_ref
      : obj_(&f), call_([](void* o, std::size_t b, std::size_t e) { (*static_cast<F*>(o))(b, e); }) {}
  void operator()(std::size_t begin, std::size_t end) const { call_(obj_, begin, end); }

 private:
  void* obj_;
  void (*call_)(void*, std::size_t, std::size_t);
};

//! The planner's TBB arena, behind a plain interface (TBB stays in cycle_context.cpp).
class ParallelArena {
 public:
  explicit ParallelArena(int threads);
  ~ParallelArena();
  //! fn(begin, end) over sub-ranges (tbb::blocked_range of `grain`) of [first, last), in parallel.
  void parallel_for(std::size_t first, std::size_t last, std::size_t grain, RangeFn fn);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! The per-sample results every evaluation writes; last_rollouts() and the result read them.
struct SampleBuffers {
  TwistBatch twists;
  std::vector<SampleStage> stages;
  RolloutBatch rollouts;
  std::vector<int> hit_static, hit_unknown;
  std::vector<double> costs[kCostTermCount];
  std::vector<double> total;
  std::vector<std::uint32_t> feasible_idx;    // per chunk, written at the chunk's offset
  std::vector<std::uint32_t> feasible_count;  // per chunk
  std::vector<std::uint32_t> pruned_count;    // per chunk
  std::vector<std::uint8_t> pruned;           // per sample
  std::vector<std::uint8_t> constraint;       // per sample: the safety constraint that rejected it (Constraint)

  void resize(std::size_t n, std::size_t k);
};

//! Which safety constraint (PlannerConfig, beyond the paper) rejected a sample.
//! (The values of RolloutRecord::rejected_constraint.)
enum Constraint : std::uint8_t { kNoConstraint = 0, kTiltEnvelope = 1, kBrakingRule = 2 };

//! What an evaluation found: the arg-min of eq. 2 (ties to the lowest index) and the counts.
struct Evaluation {
  std::size_t best = 0;  //!< n: no feasible sample
  double best_J = std::numeric_limits<double>::infinity();
  PlanCounts counts;     //!< all but `sampled`
  bool deadline_hit = false;
};

//! Everything one planning cycle's evaluation reads, and the sample-level steps the
//! evaluations share.
struct CycleContext {
  CycleContext(const PlannerConfig& config_, const CollisionChecker& checker_,
               std::span<const std::unique_ptr<CostTerm>> terms_, ParallelArena& arena_, SampleBuffers& s_,
               PathDistanceGrid& path_grid_)
      : config(config_), checker(checker_), terms(terms_), arena(arena_), s(s_), path_grid(path_grid_) {}

  // The planner's, fixed across cycles.
  const PlannerConfig& config;
  const CollisionChecker& checker;
  std::span<const std::unique_ptr<CostTerm>> terms;  //!< make_cost_terms(), CostTermId order
  ParallelArena& arena;
  SampleBuffers& s;
  PathDistanceGrid& path_grid;

  // This cycle's.
  std::chrono::steady_clock::time_point t0{};
  DynamicWindow window{};
  Twist twist_B{};        //!< the current body twist (sampler input)
  Twist previous_best{};  //!< the previous cycle's command (sampler input)
  Pose T0{};              //!< the start pose (quaternion normalised)
  double H = 0.0;       //!< horizon [s]
  std::size_t n = 0, K = 0, chunks = 0;  //!< samples (N + 2), poses per rollout, chunks of kChunk
  bool streams = false;                  //!< SamplerConfig::parallel_streams: sampled chunk by chunk
  std::uint64_t stream_seed = 0;
  const GlobalPath* path = nullptr;
  CostContext cost;
  std::array<double, kCostTermCount> w{};  //!< this mode's weights, CostTermId order
  const DistanceQuery* stat = nullptr;     //!< O_obs
  const DistanceQuery* unk = nullptr;      //!< O_u as a hard constraint (eq. 1), or null
  double d0_static = 0.0, d0_unknown = 0.0;  //!< start clearance lower bounds (rollout_bound_early_out)
  bool want_path_grid = false;
  //! The O_u bounds of the UnknownSet terms (built this cycle), or null when not pruning by them.
  const UnknownCostBounds* unknown_bounds = nullptr;
  //! PlannerConfig::unknown_terms_first: finish_pruned computes eqs. 7-8 before the rollout.
  bool unknown_first = false;
  //! PlannerConfig::unknown_fine_bound_groups: the finer bounds tried before them, or null
  //! (until build_fine_bounds()), and where they are built (null: not wanted this cycle).
  const UnknownCostBounds* unknown_fine_bounds = nullptr;
  UnknownCostBounds* fine_bounds_storage = nullptr;
  //! Builds the finer bounds once, if this cycle wants them. Not thread-safe: call it between
  //! batches (a cycle that decides after a few samples never pays for the build).
  void build_fine_bounds() {
    if (!fine_bounds_storage || unknown_fine_bounds) return;
    fine_bounds_storage->build(cost.unknown->points(), cost.field_radius_m, cost.clearance_min_distance_m,
                               static_cast<std::size_t>(config.unknown_fine_bound_groups), true);
    unknown_fine_bounds = fine_bounds_storage;
  }
  //! Pruning margin for the rounding of the terms a partial sum skips (sum w * rounding_below_zero).
  double prune_margin = 0.0;
  // Safety constraints (beyond the paper), set by begin_cycle.
  //! Tilt envelope: every pose's body-z world-z component 1 - 2(qx^2 + qy^2) must be >= tilt_floor_z
  //! = min(cos(max tilt), start's); when the start is beyond the envelope (tilt_recover), the end
  //! pose's must also exceed the start's (tilt_start_z) by kTiltRecoverEps.
  //! With a reference (tilt_ref, Planner::set_tilt_reference_B) the component is that of
  //! R up_B instead: up_z(q, tilt_up_B).
  bool tilt_on = false, tilt_recover = false, tilt_ref = false;
  double tilt_floor_z = -1.0, tilt_start_z = 1.0;
  Vec3 tilt_up_B = Vec3::UnitZ();
  //! World-z component of R(q) u: the third row of R dotted with u.
  static double up_z(double qw, double qx, double qy, double qz, const Vec3& u) {
    return 2.0 * (qx * qz - qw * qy) * u.x() + 2.0 * (qy * qz + qw * qx) * u.y() + (1.0 - 2.0 * (qx * qx + qy * qy)) * u.z();
  }
  //! Braking rule: the observed space (null = off), margin (the vehicle's reach), sample spacing
  //! along the stopping segment, latency, linear acceleration limits (body axes).
  const ObservedSpace* observed = nullptr;
  double brake_margin_m = 0.0, brake_spacing_m = 0.0, brake_latency_s = 0.0;
  std::array<double, 3> brake_accel{};

  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  //! Samples twists [first, last) when sampling by streams (else they are sampled already).
  void sample_range(std::size_t first, std::size_t last);
  double speed(std::size_t i) const {
    const double vx = s.twists.v[0][i], vy = s.twists.v[1][i], vz = s.twists.v[2][i];
    return std::sqrt(vx * vx + vy * vy + vz * vz);
  }
  //! eq. 1 against `map`: the first colliding pose of rollout i, or -1.
  int first_hit(std::size_t i, const DistanceQuery* map, double d0) const {
    if (!map || map->size() == 0) return -1;
    if (checker.rollout_clear_by_bound(d0, speed(i), H)) return -1;
    return checker.first_collision(s.rollouts, i, *map);
  }
  //! The tilt envelope over rollout i's K poses (see tilt_floor_z).
  bool within_tilt(std::size_t i) const;
  //! The braking rule for rollout i (whose K poses are computed): its stopping segment lies in
  //! observed free space, or its speed is at most kHoverSpeed.
  bool stops_in_observed_space(std::size_t i) const;
  static constexpr double kTiltRecoverEps = 1e-9;
  static constexpr double kHoverSpeed = 0.01;       //!< [m/s] at most this: no stopping segment
  static constexpr int kMaxBrakingPoints = 64;      //!< along one stopping segment (spacing grows past it)
  //! The tilt envelope (before any map query), eq. 1 against O_obs, then O_u, into
  //! hit_static[i], hit_unknown[i], then the braking rule; the safety constraint that rejected
  //! it into constraint[i]. True if valid.
  bool check_validity(std::size_t i) {
    s.constraint[i] = kNoConstraint;
    if (tilt_on && !within_tilt(i)) {
      s.hit_static[i] = s.hit_unknown[i] = -1;
      s.constraint[i] = kTiltEnvelope;
      return false;
    }
    s.hit_static[i] = first_hit(i, stat, d0_static);                              // eq. 1, O_obs
    s.hit_unknown[i] = s.hit_static[i] < 0 ? first_hit(i, unk, d0_unknown) : -1;  // eq. 1, O_u
    const bool valid = s.hit_static[i] < 0 && s.hit_unknown[i] < 0;
    if (valid && observed && !stops_in_observed_space(i)) {
      s.constraint[i] = kBrakingRule;
      return false;
    }
    return valid;
  }
  void reject(std::size_t i) {
    for (auto& cc : s.costs) cc[i] = kNaN;
    s.total[i] = kInf;
  }
  //! Pruned only if the partial sum exceeds the bound by more than the rounding of the skipped
  //! terms can explain.
  bool beyond(double partial, double bound) const {
    return partial > bound + 1e-12 * (1.0 + std::abs(bound)) + prune_margin;
  }
  //! Builds the C_path grid (same costs bit for bit) once, if this cycle wants one.
  void build_path_grid();
  bool past_deadline() const;
  //! Runs chunk(c, c + 1)... for c in [first_chunk, chunks); returns the number of chunks done
  //! (all of them unless the deadline ran out). Parallel: one wave of `threads` chunks at a
  //! time with a deadline (the wave in flight finishes, no further wave starts), else all at once.
  std::size_t run_chunks(std::size_t first_chunk, RangeFn chunk);

  //! cst[t] (exact) of the terms whose input is EndPose (0 for the others and for weight 0), of
  //! sample i, whose end pose is in slot K-1.
  void end_pose_terms(std::size_t i, double* cst) const;
  //! The rest of a sample's evaluation once its end pose (slot K-1) and its EndPose terms are
  //! known: J, or +inf if pruned against `bound` or invalid (eq. 1). Writes the sample's
  //! costs, total and hits (not `pruned`).
  double finish_pruned(std::size_t i, double* cst, double bound, bool& was_pruned);
  //! end_pose_terms then finish_pruned.
  double eval_one_pruned(std::size_t i, double bound, bool& was_pruned) {
    double cst[kCostTermCount];
    end_pose_terms(i, cst);
    return finish_pruned(i, cst, bound, was_pruned);
  }
  //! What the chunked evaluations (plain, one-pass) found in chunks [0, done_chunks): marks the
  //! samples past them not evaluated, reduces to the arg-min, counts.
  Evaluation reduce_chunks(std::size_t done_chunks);
};

//! What Planner::log_rollouts reads of the last cycle besides SampleBuffers.
struct LogSelectionInput {
  std::size_t n = 0;           //!< samples (N + 2)
  bool all_samples = true;     //!< every sample of [0, n) holds this cycle's result (plain, one-pass)
  std::span<const std::uint32_t> evaluated;  //!< else: the samples evaluated in full (best-first)
  std::size_t best = 0;        //!< the chosen sample; n: none
  std::array<double, kCostTermCount> w{};  //!< the cycle's weights
  bool all_terms_scored = false;           //!< record_all_rollouts: weight-0 terms scored too
  std::size_t poses = 0;
  double horizon_s = 0.0;
};

//! The chosen rollout, the k best others (lowest J among the samples scored in full: a pruned
//! sample has a bound, not a J) and up to k rejected ones (rollout_log.hpp). Reuses out's buffers.
void select_logged_rollouts(const SampleBuffers& s, const LogSelectionInput& in, std::size_t k, RolloutLog& out);

class PlainEvaluator {
 public:
  Evaluation run(CycleContext& c);
};

class OnePassEvaluator {
 public:
  Evaluation run(CycleContext& c);
};

class BestFirstEvaluator {
 public:
  void resize(std::size_t n);
  Evaluation run(CycleContext& c);
  //! The samples the last run evaluated in full, in evaluation order (the others were pruned
  //! or, at a deadline, not decided; their per-sample arrays are stale).
  std::span<const std::uint32_t> fully_evaluated() const { return full_; }

 private:
  struct Run;
  std::vector<std::uint32_t> full_;     // the samples evaluated in full (reserved: no allocation)
  std::vector<double> lower_;           // pass 1: lower bound of J per sample
  EndPoses ends_;                       // pass 1: end poses, contiguous
  std::vector<std::uint32_t> heap_;     // pass 2: samples not yet decided
  std::vector<std::uint32_t> batch_;    // pass 2: the batch in evaluation
  std::vector<std::uint32_t> top_;      // per chunk, its kFirstBatch smallest (L, index)
  std::vector<std::uint32_t> top_count_;  // per chunk
  std::vector<std::uint8_t> sorted_;      // per chunk: its survivor list is sorted by (L, index)
  std::vector<std::uint8_t> taken_;       // in the first batch (cleared after)
};

}  // namespace omnidwa::planner_detail
