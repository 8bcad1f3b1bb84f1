#pragma once
// The sweep result file (sweep.json): SweepResult to JSON and back.
#include <string_view>

#include "omnidwa/experiments/sweep_result.hpp"
#include "omnidwa/io/json.hpp"

namespace omnidwa::experiments {

//! The result file: format "omnidwa-sweep", version 1, scenario, scenario_file, grid, axes,
//! trials_per_config, base_seed, shard {index, count}, total_configs, complete, top_fraction,
//! configs [{index, values, weights {standard {..}, agile {..}}, success_rate, grade {NAME:
//! ..}, trials [trial_record_json]}], rankings [{grading {..}, top_count, top_configs,
//! top_relative_percent {standard {..}, agile {..}}, order}]. Weight keys are the kCostTerms
//! names.
io::Json sweep_json(const SweepResult& r);
//! Reads a result file back (rankings are recomputed from the raw records with the
//! gradings stored in it). Throws std::runtime_error naming `source` and the bad key.
SweepResult sweep_from_json(const io::Json& j, std::string_view source);

}  // namespace omnidwa::experiments
