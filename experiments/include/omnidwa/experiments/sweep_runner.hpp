#pragma once
// Running a sweep: this shard's configurations, N trials each, as one parallel batch.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "omnidwa/experiments/statistics.hpp"
#include "omnidwa/experiments/sweep_grid.hpp"
#include "omnidwa/experiments/sweep_result.hpp"
#include "omnidwa/sim/scenario.hpp"
#include "omnidwa/sim/scenario_runner.hpp"

namespace omnidwa::experiments {

struct SweepOptions {
  WeightGrid grid;
  int trials_per_config = 1;
  int jobs = 1;
  std::uint64_t base_seed = 1;  //!< trial t of EVERY configuration has trial_seed(base_seed, t)
  Shard shard;
  //! Rankings computed for each; the first is the primary one (printed by the CLI).
  std::vector<GradingWeights> gradings = {GradingWeights::baseline(), GradingWeights::facing_focused()};
  double top_fraction = 0.02;   //!< the paper's top 2 %
  std::vector<std::string> validate() const;
};

//! Runs this shard's configurations (all trials of all of them as one parallel batch on
//! `jobs` threads, via run_trial_tasks) and ranks them (rank_sweep). `progress(done, n)`
//! counts trials. `per_trial_options` gives e.g. the map cache; its out_dir is ignored (no
//! per-trial files).
SweepResult run_sweep(const sim::ScenarioSpec& spec, const SweepOptions& options,
                      const std::function<void(int done, int n)>& progress = {},
                      const sim::TrialOptions& per_trial_options = {});

}  // namespace omnidwa::experiments
