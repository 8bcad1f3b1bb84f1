#include "omnidwa/sim/scenario.hpp"

#include "omnidwa/io/result_folder.hpp"
#include "omnidwa/sim/scenario_settings.hpp"

#include <cmath>

namespace omnidwa::sim {

std::vector<std::string> SimulationSpec::validate() const { return config::range_problems(*this, "simulation"); }

std::vector<std::string> ThreatSpec::validate() const {
  std::vector<std::string> p = config::range_problems(*this, "threats");
  config::append_rebased(p, tracker.validate(), "tracker", "threats.tracker");
  return p;
}

std::vector<std::string> LogSpec::validate() const { return config::range_problems(*this, "log"); }

namespace {

//! "world.KEY[0]" or "world.KEY[0] (and N more)": names the first entry (its line in the file).
std::string first_entry(const char* key, std::size_t n) {
  std::string s = std::string("world.") + key + "[0]";
  if (n > 1) s += " (and " + std::to_string(n - 1) + " more)";
  return s;
}

}  // namespace

std::vector<std::string> ScenarioSpec::perception_problems() const {
  std::vector<std::string> p;
  if (perception.blind && perception.camera)
    p.push_back("perception.blind: true contradicts perception.camera: true (blind = no camera); remove one of them");
  if (perception.blind || perception.camera) return p;
  const std::string or_blind = ", or perception.blind: true to fly blind on purpose";
  auto unseen = [&](const char* key, std::size_t n, const char* what) {
    if (n == 0) return;
    p.push_back(first_entry(key, n) + ": " + what +
                " not in the planner's map, and perception.camera is false: the planner cannot see " + (n > 1 ? "them" : "it") +
                " and flies into " + (n > 1 ? "them" : "it") + "; set perception.camera: true (the depth camera builds O_u)" +
                or_blind);
  };
  unseen("unknown_boxes", world.unknown_boxes.size(), world.unknown_boxes.size() > 1 ? "unknown boxes" : "an unknown box");
  unseen("unknown_meshes", world.unknown_meshes.size(), world.unknown_meshes.size() > 1 ? "unknown meshes" : "an unknown mesh");
  if (!world.moving.empty() && threats.source == ThreatSpec::None)
    p.push_back(first_entry("moving_obstacles", world.moving.size()) +
                ": moving obstacle(s), and threats.source is none and perception.camera is false: nothing reports or sees "
                "them; set threats.source: artificial (ground-truth threat messages, the paper's) or tracker (with "
                "perception.camera: true), or perception.camera: true" +
                or_blind);
  return p;
}

std::vector<std::string> ScenarioSpec::validate() const {
  std::vector<std::string> p;
  auto add = [&](std::vector<std::string> v, const std::string& prefix) {
    for (auto& e : v) p.push_back(prefix + e);
  };
  if (const std::string why = io::output_name_problem(name); !why.empty()) p.push_back("name " + why);
  if (const double poses = static_cast<double>(planner.sampler.samples) * planner.poses_per_rollout; poses > kMaxRolloutPoses)
    p.push_back("planner.sampler.samples x planner.poses_per_rollout = " + format_number(poses) +
                " rollout poses, more than the budget of " + format_number(kMaxRolloutPoses) + " (~0.6 GB): lower one of them");
  add(config::range_problems(randomization, "randomization"), "");  // no validate() of its own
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
  add(log.validate(), "");
  if (threats.source == ThreatSpec::Tracker && !perception.camera)
    p.push_back("threats.source: tracker needs perception.camera: true");
  add(perception_problems(), "");
  add(recovery.validate(), "");
  add(faults.validate(), "");
  add(config::range_problems(robustness, "robustness"), "");
  add(robustness.disturbance.validate(), "");  // a group: range_problems does not enter it
  if (faults.rotor.active()) {
    if (dynamics.kind != ActuatorKind::Rotors)
      p.push_back("faults.rotor.index: the vehicle's actuator is not rotors (simulation.actuator: box); a rotor cannot fail");
    else if (faults.rotor.rotor >= static_cast<int>(dynamics.rotors.size()))
      p.push_back("faults.rotor.index must be < the vehicle's rotor count " + std::to_string(dynamics.rotors.size()) + ", got " +
                  std::to_string(faults.rotor.rotor));
  }
  if (recovery.enabled && !(recovery.trigger_time_s < supervisor.stall_time_s))
    p.push_back("recovery.trigger_time_s must be < supervisor.stall_time_s (" + format_number(supervisor.stall_time_s) +
                "), got " + format_number(recovery.trigger_time_s));
  if (path.empty() && !path_plan) p.push_back("path: no waypoints");
  if (path_plan) {
    if (!all_finite(path_plan->start.p_W) || !all_finite(path_plan->goal.p_W))
      p.push_back("path.plan: start and goal must be finite");
    if (!(std::isfinite(path_plan->time_s) && path_plan->time_s > 0))
      p.push_back("path.plan.time_s must be > 0, got " + format_number(path_plan->time_s));
    if (path_plan->iterations < 1) p.push_back("path.plan.iterations must be >= 1, got " + std::to_string(path_plan->iterations));
    if (!(std::isfinite(path_plan->margin_m) && path_plan->margin_m > 0))
      p.push_back("path.plan.margin_m must be > 0, got " + format_number(path_plan->margin_m));
    if (path_plan->planner != "rrtstar" && path_plan->planner != "informed_rrtstar" && path_plan->planner != "bitstar")
      p.push_back("path.plan.planner must be one of rrtstar, informed_rrtstar, bitstar, got '" + path_plan->planner + "'");
  }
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
