#include "omnidwa/sim/scenario.hpp"

#include "omnidwa/sim/scenario_settings.hpp"

#include <cmath>

namespace omnidwa::sim {

std::vector<std::string> SimulationSpec::validate() const { return config::range_problems(*this, "simulation"); }

std::vector<std::string> ThreatSpec::validate() const {
  std::vector<std::string> p = config::range_problems(*this, "threats");
  config::append_rebased(p, tracker.validate(), "tracker", "threats.tracker");
  return p;
}

std::vector<std::string> ScenarioSpec::validate() const {
  std::vector<std::string> p;
  auto add = [&](std::vector<std::string> v, const std::string& prefix) {
    for (auto& e : v) p.push_back(prefix + e);
  };
  add(vehicle.validate(), "vehicle.");
  add(body.validate(), "body.");
  add(dynamics.validate(), "dynamics.");
  add(planner.validate(), "");
  add(map.validate(), "map.");
  config::append_rebased(p, local_map.validate(), "local_map", "map");
  add(sim.validate(), "");
  add(perception.camera_params.validate(), "perception.camera_params.");
  config::append_rebased(p, perception.unknown.validate(), "unknown_obstacles", "perception.unknown");
  config::append_rebased(p, perception.observed.validate(), "observed_space", "perception.observed");
  add(threats.validate(), "");
  add(evasion.validate(), "");
  add(supervisor.validate(), "");
  add(facing.validate(), "");
  if (threats.source == ThreatSpec::Tracker && !perception.camera)
    p.push_back("threats.source: tracker needs perception.camera: true");
  if (path.empty()) p.push_back("path: no waypoints");
  if (start && (!all_finite(*start) || std::abs(start->q_W_B.norm() - 1.0) > kQuatNormTolerance))
    p.push_back("start: pose must be finite with a unit quaternion");
  if (p.empty()) {
    // The planner must be able to sample at the physics rate's multiples.
    const double steps = planner.period_s * dynamics.physics_rate_hz;
    if (std::abs(steps - std::round(steps)) > 1e-6)
      p.push_back("planner.period_s (" + std::to_string(planner.period_s) +
                  ") must be a whole number of physics steps (physics_rate_hz " + std::to_string(dynamics.physics_rate_hz) + ")");
    // The local map must hold every static point a rollout can touch: reach = the farthest a
    // sphere surface can get from the vehicle within the horizon (|v_max| H plus the inflated
    // bounding radius).
    const auto& vm = vehicle.limits.velocity_max;
    const double vmax = std::sqrt(vm[0] * vm[0] + vm[1] * vm[1] + vm[2] * vm[2]);
    const Sphere b = vehicle.bounding_sphere();
    const double reach = vmax * planner.horizon_s + b.center_B.norm() + b.radius_m + vehicle.inflation_m;
    if (local_map.exact_reach_m() < reach)
      p.push_back("map: local_radius_m - local_refresh_m - background_slack_m (" + std::to_string(local_map.exact_reach_m()) +
                  " m) must be >= the rollout reach " + std::to_string(reach) + " m (|v_max| * horizon + inflated bounding radius)");
  }
  return p;
}

}  // namespace omnidwa::sim
