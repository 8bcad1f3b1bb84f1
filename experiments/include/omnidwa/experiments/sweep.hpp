#pragma once
// Weight-tuning grid search (paper section III-C, "6D-DWA Weight Tuning"): a grid over the
// cost weights, N trials per configuration, every trial graded (statistics.hpp), the
// configurations ranked by their mean grade, and the top 2 % averaged as RELATIVE weights
// (weight / sum of the set's weights, per term, in percent; the paper: w_goal ~37 %,
// w_head ~31 %). Sweeps shard over machines (`--shard K/M`) and merge back exactly: the
// result files keep every configuration's raw per-trial metrics, and rankings are always
// recomputed from them.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "omnidwa/io/json.hpp"
#include "omnidwa/sim/scenario.hpp"
#include "omnidwa/sim/statistics.hpp"
#include "omnidwa/sim/trials.hpp"

namespace omnidwa::sim {

//! One swept weight: key "goal" | "path" | "head" | "look" | "clear" | "face" (the Standard
//! weights, eq. 2), or the same prefixed "agile." (the Agile weights, eq. 9).
struct WeightAxis {
  std::string key;
  std::vector<double> values;
};

//! Axes in CANONICAL order (standard goal, path, head, look, clear, face, then agile.* in
//! the same order), whatever order the text gave them in.
struct WeightGrid {
  std::vector<WeightAxis> axes;
  //! Canonical text ("goal=10:50:10,head=0:40:10"), the same for equivalent inputs.
  std::string text;
  //! Product of the axis sizes (before all-zero configurations are dropped).
  std::size_t product_size() const;
};

//! Parses `KEY=SPEC[,KEY=SPEC...]`, SPEC = `start:stop:step` (values start, start + step,
//! ... while <= stop + 1e-9 step, i.e. stop inclusive when it lies on the grid; each value
//! computed as start + i step and rounded to 1e-9) or one value `v`. Whitespace around
//! tokens is ignored. Throws std::invalid_argument naming the bad token for: a token without
//! '=', an unknown key, a key given twice, a value that is not a finite number, a negative
//! value, step <= 0, stop < start, more than 10000 values on an axis or 10^6 configurations.
WeightGrid parse_weight_grid(std::string_view text);

struct SweepConfig {
  int index = 0;                  //!< 0-based, in enumeration order
  std::vector<double> values;     //!< one per axis, in axis order
  CostWeights standard;           //!< the full weight sets this configuration flies with
  CostWeights agile;
};

//! The Cartesian product in a fixed order: row-major over the canonical axes (the first axis
//! varies slowest, the last fastest); weights not on an axis keep `base`'s values.
//! Configurations whose Standard weights are all zero are dropped (J would be constant) and
//! the rest numbered 0, 1, 2, ... contiguously.
std::vector<SweepConfig> enumerate_grid(const WeightGrid& grid, const PlannerConfig& base);

//! Shard K of M (1 <= K <= M): configuration i belongs to it iff i % M == K - 1, so shards
//! interleave and each gets a similar mix of cheap and expensive configurations.
struct Shard {
  int index = 1;
  int count = 1;
  bool contains(int config_index) const { return config_index % count == index - 1; }
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};
//! "K/M"; std::invalid_argument naming the text otherwise.
Shard parse_shard(std::string_view text);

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

//! Runs this shard's configurations (all trials of all of them as one parallel batch on
//! `jobs` threads, via run_trial_tasks) and ranks them. `progress(done, n)` counts trials.
//! `per_trial_options` gives e.g. the map cache; its out_dir is ignored (no per-trial files).
SweepResult run_sweep(const ScenarioSpec& spec, const SweepOptions& options,
                      const std::function<void(int done, int n)>& progress = {},
                      const TrialOptions& per_trial_options = {});

//! Recomputes every ranking from the raw per-trial records (deterministic: the same records
//! give the same grades, order and averages bit for bit).
void rank_sweep(SweepResult& r, const std::vector<GradingWeights>& gradings);

//! The result file: format "omnidwa-sweep", version 1, scenario, scenario_file, grid, axes,
//! trials_per_config, base_seed, shard {index, count}, total_configs, complete, top_fraction,
//! configs [{index, values, weights {standard {..}, agile {..}}, success_rate, grade {NAME:
//! ..}, trials [trial_record_json]}], rankings [{grading {..}, top_count, top_configs,
//! top_relative_percent {standard {..}, agile {..}}, order}].
io::Json sweep_json(const SweepResult& r);
//! Reads a result file back (rankings are recomputed from the raw records with the
//! gradings stored in it). Throws std::runtime_error naming `source` and the bad key.
SweepResult sweep_from_json(const io::Json& j, std::string_view source);

//! Merges shard results of one sweep: same scenario, grid, trials per config, base seed,
//! shard count, total configurations and gradings (else std::runtime_error naming the file
//! and the field that differs), no configuration twice; the result is shard 1/1 and, when
//! every configuration is present, equal to the unsharded run (same ranking and averages).
//! Missing configurations are an error naming the missing shards unless allow_partial.
//! `sources` names the inputs in messages (parallel to `shards`).
SweepResult merge_sweeps(std::vector<SweepResult> shards, const std::vector<std::string>& sources,
                         bool allow_partial = false);

}  // namespace omnidwa::sim
