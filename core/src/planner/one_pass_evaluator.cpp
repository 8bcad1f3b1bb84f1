#include "cycle_context.hpp"

#include <algorithm>

namespace omnidwa::planner_detail {

// One-pass branch and bound (PlannerConfig::prune_by_cost_bound without best_first): each chunk
// evaluates its samples in order against the best J so far, the end-pose terms and the bounds
// first (CycleContext::finish_pruned); the same values as the plain evaluation for every sample
// it does not prune.
Evaluation OnePassEvaluator::run(CycleContext& c) {
  c.build_path_grid();
  c.build_fine_bounds();  // one pass evaluates many samples in full
  SampleBuffers& s = c.s;
  const std::size_t n = c.n;
  // The bound every chunk starts from: the better of the current and previous-best commands
  // (slots 0 and 1, evaluated in full first), so it is the same for any thread count.
  double seed_bound = CycleContext::kInf;
  {
    bool dummy;
    compute_end_poses(c.T0, s.twists, c.H, 0, std::min<std::size_t>(2, n), nullptr, &s.rollouts);
    for (std::size_t i = 0; i < std::min<std::size_t>(2, n); ++i)
      seed_bound = std::min(seed_bound, c.eval_one_pruned(i, CycleContext::kInf, dummy));
  }
  auto eval_chunk = [&](std::size_t ch) {
    const std::size_t first = ch * kChunk, last = std::min(n, first + kChunk);
    c.sample_range(std::max<std::size_t>(first, 2), last);
    if (last > 2) compute_end_poses(c.T0, s.twists, c.H, std::max<std::size_t>(first, 2), last, nullptr, &s.rollouts);
    std::uint32_t nf = 0, np = 0;
    double bound = seed_bound;
    for (std::size_t i = first; i < last; ++i) {
      double J;
      bool was_pruned = false;
      if (i < 2) J = s.total[i];  // evaluated for the seed bound
      else J = c.eval_one_pruned(i, bound, was_pruned);
      s.pruned[i] = was_pruned;
      np += was_pruned;
      if (J < CycleContext::kInf) {
        s.feasible_idx[first + nf++] = static_cast<std::uint32_t>(i);
        bound = std::min(bound, J);
      }
    }
    s.feasible_count[ch] = nf;
    s.pruned_count[ch] = np;
  };
  auto chunks = [&](std::size_t b, std::size_t e) {
    for (std::size_t ch = b; ch != e; ++ch) eval_chunk(ch);
  };
  // Chunk 0 runs first and alone, and its best J tightens the bound every later chunk starts
  // from (the same for any thread count: chunk 0's result does not depend on it).
  std::size_t first_chunk = 0;
  if (c.chunks > 1) {
    eval_chunk(0);
    for (std::uint32_t j = 0; j < s.feasible_count[0]; ++j) seed_bound = std::min(seed_bound, s.total[s.feasible_idx[j]]);
    first_chunk = 1;
  }
  return c.reduce_chunks(c.run_chunks(first_chunk, chunks));
}

}  // namespace omnidwa::planner_detail
