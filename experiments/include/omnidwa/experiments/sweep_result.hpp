#pragma once
// The result of a sweep (or of one shard of it): every configuration's raw per-trial
// records and the rankings computed from them (sweep_ranking.hpp).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "omnidwa/cost_weights.hpp"
#include "omnidwa/experiments/statistics.hpp"
#include "omnidwa/experiments/sweep_grid.hpp"
#include "omnidwa/experiments/trials.hpp"

namespace omnidwa::experiments {

struct ConfigResult {
  SweepConfig config;
  std::vector<TrialRecord> trials;  //!< ordered by trial index
  double success_rate() const;
};

//! One grading's view of the (present) configurations.
struct SweepRanking {
  GradingWeights grading;
  std::vector<double> grades;      //!< mean trial grade, parallel to SweepResult::configs
  std::vector<int> order;          //!< config indices, best (lowest grade) first; ties by index
  int top_count = 0;               //!< max(1, floor(top_fraction * configs present))
  //! Mean over the top configurations of 100 w_k / sum_j w_j, per term (CostTermId order),
  //! for the Standard and the Agile set. A set whose weights sum to 0 contributes 0.
  std::array<double, kCostTermCount> top_relative_standard_pct{};
  std::array<double, kCostTermCount> top_relative_agile_pct{};
};

struct SweepResult {
  std::string scenario;
  std::string scenario_file;
  std::string grid;               //!< canonical grid text
  std::vector<std::string> axes;  //!< axis keys, in order
  int trials_per_config = 1;
  std::uint64_t base_seed = 1;
  Shard shard;
  int total_configs = 0;          //!< in the whole grid (all shards)
  double top_fraction = 0.02;
  std::vector<ConfigResult> configs;  //!< the configurations present, ordered by index
  std::vector<SweepRanking> rankings; //!< one per grading (rank_sweep)
  bool complete() const { return static_cast<int>(configs.size()) == total_configs; }
  bool has_agile_axes() const;
};

}  // namespace omnidwa::experiments
