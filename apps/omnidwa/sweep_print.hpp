#pragma once
// Shared by `omnidwa sweep` and `omnidwa merge`: the ranking summary printed at the end.
#include <fmt/core.h>

#include <string>
#include <vector>

#include "omnidwa/experiments/sweep.hpp"

namespace omnidwa::cli {

//! Primary grading first; every other preset after it.
inline std::vector<experiments::GradingWeights> gradings_with_primary(const std::string& primary) {
  std::vector<experiments::GradingWeights> g{experiments::GradingWeights::by_name(primary)};
  for (const auto& p : {experiments::GradingWeights::baseline(), experiments::GradingWeights::facing_focused()})
    if (p.name != g.front().name) g.push_back(p);
  return g;
}

inline std::string relative_text(const std::array<double, kCostTermCount>& pct) {
  std::string s;
  for (int t = 0; t < kCostTermCount; ++t) {
    if (t >= 4 && pct[t] == 0.0) continue;  // clear / face: zero in Standard mode
    s += fmt::format("{}{} {:.1f} %", s.empty() ? "" : ", ", to_string(static_cast<CostTermId>(t)), pct[t]);
  }
  return s;
}

inline void print_sweep_summary(const experiments::SweepResult& r, const std::string& file) {
  fmt::print("\n  {:<24} {} of {} configurations, {} trial(s) each, base seed {}\n", "configurations", r.configs.size(),
             r.total_configs, r.trials_per_config, r.base_seed);
  if (!r.complete())
    fmt::print("  {:<24} shard {}: ranking of this shard only; `omnidwa merge` all shards for the result\n", "partial",
               r.shard.text());
  for (std::size_t k = 0; k < r.rankings.size(); ++k) {
    const auto& rk = r.rankings[k];
    fmt::print("\n  grading '{}'{}: top {:.0f} % = {} configuration(s)\n", rk.grading.name, k == 0 ? " (primary)" : "",
               100.0 * r.top_fraction, rk.top_count);
    fmt::print("    {:<22} {}\n", "relative weights", relative_text(rk.top_relative_standard_pct));
    if (r.has_agile_axes()) fmt::print("    {:<22} {}\n", "relative agile weights", relative_text(rk.top_relative_agile_pct));
    if (k == 0) fmt::print("    {:<22} goal ~37 %, head ~31 % (section III-C)\n", "paper");
    for (int i = 0; i < std::min<int>(3, static_cast<int>(rk.order.size())); ++i) {
      const int idx = rk.order[i];
      std::size_t pos = 0;
      while (pos < r.configs.size() && r.configs[pos].config.index != idx) ++pos;
      const auto& c = r.configs[pos];
      std::string w;
      for (std::size_t a = 0; a < r.axes.size(); ++a) w += fmt::format("{}{}={:g}", a ? " " : "", r.axes[a], c.config.values[a]);
      fmt::print("    {:<22} #{} {}: grade {:.4f}, success {:.0f} %\n", i == 0 ? "best configurations" : "", idx, w,
                 rk.grades[pos], 100.0 * c.success_rate());
    }
  }
  fmt::print("\n  {:<24} {}\n", "result file", file);
}

}  // namespace omnidwa::cli
