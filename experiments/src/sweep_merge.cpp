#include "omnidwa/experiments/sweep_merge.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "omnidwa/experiments/sweep_ranking.hpp"

namespace omnidwa::experiments {
namespace {

bool same_grading(const GradingWeights& a, const GradingWeights& b) {
  return a.name == b.name && a.cross_track == b.cross_track && a.heading == b.heading && a.distance == b.distance &&
         a.lookahead == b.lookahead && a.cross_track_ref_m == b.cross_track_ref_m &&
         a.heading_ref_deg == b.heading_ref_deg && a.lookahead_ref_deg == b.lookahead_ref_deg &&
         a.collision_penalty == b.collision_penalty;
}

}  // namespace

SweepResult merge_sweeps(std::vector<SweepResult> shards, const std::vector<std::string>& sources, bool allow_partial) {
  if (shards.empty()) throw std::runtime_error("merge: no input files");
  auto name = [&](std::size_t i) { return i < sources.size() ? sources[i] : "input " + std::to_string(i + 1); };
  const SweepResult& a = shards.front();
  std::vector<GradingWeights> gradings;
  for (const auto& k : a.rankings) gradings.push_back(k.grading);
  std::set<int> shard_ids;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const SweepResult& b = shards[i];
    auto differ = [&](const std::string& field, const std::string& va, const std::string& vb) {
      return std::runtime_error("merge: " + name(i) + ": " + field + " is " + vb + ", but " + name(0) + " has " + va +
                                " (not shards of the same sweep)");
    };
    if (b.scenario != a.scenario) throw differ("scenario", a.scenario, b.scenario);
    if (b.grid != a.grid) throw differ("grid", a.grid, b.grid);
    if (b.trials_per_config != a.trials_per_config)
      throw differ("trials_per_config", std::to_string(a.trials_per_config), std::to_string(b.trials_per_config));
    if (b.base_seed != a.base_seed) throw differ("base_seed", std::to_string(a.base_seed), std::to_string(b.base_seed));
    if (b.shard.count != a.shard.count) throw differ("shard count", std::to_string(a.shard.count), std::to_string(b.shard.count));
    if (b.total_configs != a.total_configs)
      throw differ("total_configs", std::to_string(a.total_configs), std::to_string(b.total_configs));
    if (b.top_fraction != a.top_fraction) throw differ("top_fraction", std::to_string(a.top_fraction), std::to_string(b.top_fraction));
    bool same = b.rankings.size() == gradings.size();
    for (std::size_t k = 0; same && k < gradings.size(); ++k) same = same_grading(b.rankings[k].grading, gradings[k]);
    if (!same) throw differ("the gradings", "other ones", "different ones");
    if (!shard_ids.insert(b.shard.index).second)
      throw std::runtime_error("merge: " + name(i) + ": shard " + b.shard.text() + " given twice");
  }
  SweepResult m = a;
  m.configs.clear();
  std::set<int> seen;
  for (std::size_t i = 0; i < shards.size(); ++i)
    for (auto& c : shards[i].configs) {
      if (!seen.insert(c.config.index).second)
        throw std::runtime_error("merge: " + name(i) + ": configuration " + std::to_string(c.config.index) + " appears twice");
      m.configs.push_back(std::move(c));
    }
  std::sort(m.configs.begin(), m.configs.end(), [](const auto& x, const auto& y) { return x.config.index < y.config.index; });
  if (!m.complete() && !allow_partial) {
    std::string missing;
    for (int k = 1; k <= a.shard.count; ++k)
      if (!shard_ids.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(a.shard.count);
    throw std::runtime_error("merge: " + std::to_string(m.configs.size()) + " of " + std::to_string(m.total_configs) +
                             " configurations present; missing shard(s): " + (missing.empty() ? "(none; incomplete shard files)" : missing));
  }
  m.shard = {1, 1};
  rank_sweep(m, gradings);
  return m;
}

}  // namespace omnidwa::experiments
