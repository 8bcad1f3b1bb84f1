#pragma once
// `path: {plan: {start, goal, planner, time_s, iterations, margin_m}}` (issue 14): the scenario's
// global path planned by omnidwa::global over its known meshes' static map (the map the
// planner flies with), seeded with the scenario's seed, so every trial flies the same path.
#include <filesystem>
#include <string>

#include "omnidwa/sim/scenario.hpp"

namespace omnidwa::sim {

//! Plans spec.path from spec.path_plan (no-op without it). The search box is the start and
//! goal's bounding box grown by margin_m. Throws std::runtime_error naming the scenario and
//! the problem: "path.plan: start (x, y, z) ... is in collision: sphere 3 (...) within r_inf
//! of static obstacle point (...)", "... goal ...", "path.plan: no path found by bitstar within
//! N iterations / T s". cache_dir: the static-map cache (empty: none).
void plan_scenario_path(ScenarioSpec& spec, const std::filesystem::path& cache_dir = {});

}  // namespace omnidwa::sim
