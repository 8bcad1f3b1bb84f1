#include "cycle_context.hpp"

#include <algorithm>

namespace omnidwa::planner_detail {

// Plain evaluation: every rollout of every chunk, eq. 1, then every term over the valid ones
// (also the record_all_rollouts path: then every term is scored, weight 0 included).
Evaluation PlainEvaluator::run(CycleContext& c) {
  c.build_path_grid();
  SampleBuffers& s = c.s;
  const bool record = c.config.record_all_rollouts;
  auto eval_chunk = [&](std::size_t ch) {
    const std::size_t first = ch * kChunk, last = std::min(c.n, first + kChunk);
    c.sample_range(std::max<std::size_t>(first, 2), last);
    compute_rollouts(c.T0, s.twists, c.H, s.rollouts, first, last);
    std::uint32_t nf = 0;
    for (std::size_t i = first; i < last; ++i) {
      s.pruned[i] = 0;
      if (c.check_validity(i)) s.feasible_idx[first + nf++] = static_cast<std::uint32_t>(i);
      else c.reject(i);
    }
    s.feasible_count[ch] = nf;
    s.pruned_count[ch] = 0;
    const std::span<const std::uint32_t> idx(s.feasible_idx.data() + first, nf);
    for (const auto& term : c.terms) {
      const int t = static_cast<int>(term->id());
      if (c.w[t] == 0.0 && !record) {
        for (auto i : idx) s.costs[t][i] = 0.0;  // weight 0: not evaluated, contributes 0
        continue;
      }
      term->score(c.cost, s.rollouts, idx, s.costs[t]);
    }
    for (auto i : idx) {
      double J = 0.0;  // eq. 2, summed in CostTermId order
      for (int t = 0; t < kCostTermCount; ++t) J += c.w[t] * s.costs[t][i];
      s.total[i] = J;
    }
  };
  auto chunks = [&](std::size_t b, std::size_t e) {
    for (std::size_t ch = b; ch != e; ++ch) eval_chunk(ch);
  };
  return c.reduce_chunks(c.run_chunks(0, chunks));
}

}  // namespace omnidwa::planner_detail
