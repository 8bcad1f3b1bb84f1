#include "omnidwa/experiments/sweep_ranking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "omnidwa/validation.hpp"

namespace omnidwa::experiments {
namespace {

void add_relative(const CostWeights& w, std::array<double, kCostTermCount>& acc) {
  const auto a = w.as_array();
  double sum = 0.0;
  for (double x : a) sum += x;
  if (!(sum > 0.0)) return;
  for (int t = 0; t < kCostTermCount; ++t) acc[t] += 100.0 * a[t] / sum;
}

}  // namespace

void rank_sweep(SweepResult& r, const std::vector<GradingWeights>& gradings) {
  r.rankings.clear();
  const int n = static_cast<int>(r.configs.size());
  for (const auto& g : gradings) {
    throw_if_invalid(g.validate(), "grading '" + g.name + "'");
    SweepRanking k;
    k.grading = g;
    k.grades.resize(r.configs.size());
    for (int i = 0; i < n; ++i) {
      const auto& trials = r.configs[i].trials;
      double sum = 0.0;
      for (const auto& t : trials) sum += grade_trial(t.graded(), g);
      k.grades[i] = trials.empty() ? std::numeric_limits<double>::quiet_NaN() : sum / static_cast<double>(trials.size());
    }
    std::vector<int> pos(n);
    for (int i = 0; i < n; ++i) pos[i] = i;
    std::sort(pos.begin(), pos.end(), [&](int a, int b) {
      const double ga = k.grades[a], gb = k.grades[b];
      const bool na = std::isnan(ga), nb = std::isnan(gb);
      if (na != nb) return nb;  // NaN (no trials) last
      if (!na && ga != gb) return ga < gb;
      return r.configs[a].config.index < r.configs[b].config.index;
    });
    for (int p : pos) k.order.push_back(r.configs[p].config.index);
    k.top_count = n == 0 ? 0 : std::clamp(static_cast<int>(std::floor(r.top_fraction * n + 1e-9)), 1, n);
    for (int i = 0; i < k.top_count; ++i) {
      add_relative(r.configs[pos[i]].config.standard, k.top_relative_standard_pct);
      add_relative(r.configs[pos[i]].config.agile, k.top_relative_agile_pct);
    }
    for (int t = 0; t < kCostTermCount && k.top_count > 0; ++t) {
      k.top_relative_standard_pct[t] /= k.top_count;
      k.top_relative_agile_pct[t] /= k.top_count;
    }
    r.rankings.push_back(std::move(k));
  }
}

}  // namespace omnidwa::experiments
