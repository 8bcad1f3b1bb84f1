#pragma once
// Merging the shard results of one sweep (`omnidwa merge`).
#include <string>
#include <vector>

#include "omnidwa/experiments/sweep_result.hpp"

namespace omnidwa::experiments {

//! Merges shard results of one sweep: same scenario, grid, trials per config, base seed,
//! shard count, total configurations and gradings (else std::runtime_error naming the file
//! and the field that differs), no configuration twice; the result is shard 1/1 and, when
//! every configuration is present, equal to the unsharded run (same ranking and averages).
//! Missing configurations are an error naming the missing shards unless allow_partial.
//! `sources` names the inputs in messages (parallel to `shards`).
SweepResult merge_sweeps(std::vector<SweepResult> shards, const std::vector<std::string>& sources,
                         bool allow_partial = false);

}  // namespace omnidwa::experiments
