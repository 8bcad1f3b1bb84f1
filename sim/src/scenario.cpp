#include "omnidwa/sim/scenario.hpp"

#include <cmath>

namespace omnidwa::sim {

std::vector<std::string> SimulationSpec::validate() const {
  std::vector<std::string> p;
  auto positive = [&](const char* n, double v) {
    if (!std::isfinite(v) || v <= 0.0) p.push_back(std::string("simulation.") + n + " must be finite and > 0, got " + std::to_string(v));
  };
  positive("timeout_s", timeout_s);
  positive("stall_time_s", stall_time_s);
  positive("ground_truth_cap_m", ground_truth_cap_m);
  if (!std::isfinite(stall_progress_m) || stall_progress_m < 0.0)
    p.push_back("simulation.stall_progress_m must be finite and >= 0, got " + std::to_string(stall_progress_m));
  if (!std::isfinite(latency.fixed_s) || latency.fixed_s < 0.0)
    p.push_back("simulation.latency.fixed_s must be finite and >= 0, got " + std::to_string(latency.fixed_s));
  for (auto& e : ground_truth.validate("simulation.ground_truth_")) p.push_back(std::move(e));
  return p;
}

std::vector<std::string> ThreatSpec::validate() const {
  std::vector<std::string> p;
  auto nonneg = [&](const char* n, double v) {
    if (!std::isfinite(v) || v < 0.0) p.push_back(std::string("threats.") + n + " must be finite and >= 0, got " + std::to_string(v));
  };
  nonneg("latency_s", latency_s);
  nonneg("position_noise_m", position_noise_m);
  nonneg("velocity_noise_mps", velocity_noise_mps);
  if (!std::isfinite(cluster_tolerance_m) || cluster_tolerance_m <= 0.0)
    p.push_back("threats.cluster_tolerance_m must be finite and > 0, got " + std::to_string(cluster_tolerance_m));
  if (cluster_min_points < 1) p.push_back("threats.cluster_min_points must be >= 1, got " + std::to_string(cluster_min_points));
  for (auto& e : tracker.validate()) p.push_back("threats.tracker." + e);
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
  add(local_map.validate(), "map.");
  add(sim.validate(), "");
  add(perception.camera_params.validate(), "perception.camera.");
  add(perception.unknown.validate(), "perception.unknown.");
  add(threats.validate(), "");
  add(evasion.validate(), "evasion.");
  add(supervisor.validate(), "supervisor.");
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
