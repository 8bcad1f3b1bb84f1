#pragma once
// Weight-tuning grid search (paper section III-C, "6D-DWA Weight Tuning"): a grid over the
// cost weights, N trials per configuration, every trial graded (statistics.hpp), the
// configurations ranked by their mean grade, and the top 2 % averaged as RELATIVE weights
// (weight / sum of the set's weights, per term, in percent; the paper: w_goal ~37 %,
// w_head ~31 %). Sweeps shard over machines (`--shard K/M`) and merge back exactly: the
// result files keep every configuration's raw per-trial metrics, and rankings are always
// recomputed from them.
//
// One concept per header, all included here:
//   sweep_grid.hpp     grid keys and parsing, enumeration, shards
//   sweep_result.hpp   the result of a sweep (configurations, trials, rankings)
//   sweep_ranking.hpp  ranking by mean grade, top-fraction relative weights
//   sweep_runner.hpp   SweepOptions, run_sweep
//   sweep_file.hpp     sweep.json, both ways
//   sweep_merge.hpp    merging shard results
#include "omnidwa/experiments/sweep_file.hpp"
#include "omnidwa/experiments/sweep_grid.hpp"
#include "omnidwa/experiments/sweep_merge.hpp"
#include "omnidwa/experiments/sweep_ranking.hpp"
#include "omnidwa/experiments/sweep_result.hpp"
#include "omnidwa/experiments/sweep_runner.hpp"
