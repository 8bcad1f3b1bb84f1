#include "omnidwa/planner_config.hpp"

#include <cmath>

namespace omnidwa {

std::vector<std::string> PlannerConfig::validate() const {
  std::vector<std::string> p;
  auto positive = [&](const char* n, double v) {
    if (!std::isfinite(v) || v <= 0.0) p.push_back(std::string("planner.") + n + " must be finite and > 0, got " + std::to_string(v));
  };
  positive("period_s", period_s);
  positive("horizon_s", horizon_s);
  positive("field_radius_m", field_radius_m);
  positive("clearance_min_distance_m", clearance_min_distance_m);
  positive("max_quaternion_norm_error", max_quaternion_norm_error);
  if (!std::isfinite(deadline_s) || deadline_s < 0.0) p.push_back("planner.deadline_s must be finite and >= 0, got " + std::to_string(deadline_s));
  if (!std::isfinite(agile_trigger_radius_m) || agile_trigger_radius_m < 0.0)
    p.push_back("planner.agile_trigger_radius_m must be finite and >= 0, got " + std::to_string(agile_trigger_radius_m));
  if (!std::isfinite(path_grid_cell_m) || path_grid_cell_m < 0.0)
    p.push_back("planner.path_grid_cell_m must be finite and >= 0, got " + std::to_string(path_grid_cell_m));
  if (!std::isfinite(path_window_behind_m) || path_window_behind_m < 0.0)
    p.push_back("planner.path_window_behind_m must be finite and >= 0, got " + std::to_string(path_window_behind_m));
  positive("path_window_ahead_m", path_window_ahead_m);
  if (poses_per_rollout < 1 || poses_per_rollout > 1000)
    p.push_back("planner.poses_per_rollout must be in [1, 1000], got " + std::to_string(poses_per_rollout));
  if (threads < 1) p.push_back("planner.threads must be >= 1, got " + std::to_string(threads));
  for (auto& e : sampler.validate()) p.push_back(std::move(e));
  for (auto& e : standard.validate("planner.weights.standard")) p.push_back(std::move(e));
  for (auto& e : agile.validate("planner.weights.agile")) p.push_back(std::move(e));
  for (auto& e : path.validate()) p.push_back(std::move(e));
  for (auto& e : validate_safety()) p.push_back(std::move(e));
  return p;
}

PlannerConfig PlannerConfig::paper_faithful() const {
  PlannerConfig c = *this;
  c.collision = {};
  c.path_grid_cell_m = 0.0;
  c.prune_by_cost_bound = false;
  return c;
}

}  // namespace omnidwa
