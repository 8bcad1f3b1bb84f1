#pragma once
// Ranking a sweep's configurations by their mean trial grade (statistics.hpp) and averaging
// the top fraction's relative weights (paper section III-C: the top 2 %).
#include <vector>

#include "omnidwa/experiments/statistics.hpp"
#include "omnidwa/experiments/sweep_result.hpp"

namespace omnidwa::experiments {

//! Recomputes every ranking from the raw per-trial records (deterministic: the same records
//! give the same grades, order and averages bit for bit). Throws std::invalid_argument for
//! an invalid grading.
void rank_sweep(SweepResult& r, const std::vector<GradingWeights>& gradings);

}  // namespace omnidwa::experiments
