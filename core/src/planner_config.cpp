#include "omnidwa/planner_config.hpp"
#include "omnidwa/config/planner_settings.hpp"

#include <cmath>

namespace omnidwa {

const char* to_string(EmergencyBrake b) {
  switch (b) {
    case EmergencyBrake::Window: return "window";
    case EmergencyBrake::Stop: return "stop";
  }
  return "?";
}

std::vector<std::string> PlannerConfig::validate() const {
  std::vector<std::string> p = config::range_problems(*this, "planner");
  config::append_rebased(p, sampler.validate(), "sampler", "planner.sampler");
  for (auto& e : standard.validate("planner.weights.standard")) p.push_back(std::move(e));
  for (auto& e : agile.validate("planner.weights.agile")) p.push_back(std::move(e));
  config::append_rebased(p, path.validate(), "path_tracking", "planner.path_tracking");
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
