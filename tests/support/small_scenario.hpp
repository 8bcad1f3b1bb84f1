#pragma once
// A small, fast scenario built in code for the trials / sweep tests: the default omnicopter
// (vehicles/omnicopter.yaml), a straight 1.5 m path along +x at z = 1.5 m in an empty world,
// few samples and a short timeout, so that one closed-loop trial takes a fraction of a second.
#include <filesystem>
#include <vector>

#include "omnidwa/io/vehicle_io.hpp"
#include "omnidwa/sim/scenario.hpp"
#include "omnidwa/sim/scenario_io.hpp"

namespace omnidwa::test {

inline sim::ScenarioSpec small_scenario(double length_m = 1.5, int samples = 150) {
  const auto vehicle_file = std::filesystem::path(OMNIDWA_SOURCE_DIR) / "vehicles" / "omnicopter.yaml";
  sim::ScenarioSpec s;
  s.name = "small";
  s.vehicle = io::load_vehicle(vehicle_file);
  sim::load_vehicle_simulation(vehicle_file, s.dynamics, s.body);
  std::vector<Waypoint> w;
  const int n = static_cast<int>(length_m / 0.1 + 0.5);
  for (int i = 0; i <= n; ++i) w.push_back({Vec3(0.1 * i, 0.0, 1.5), Quat::Identity()});
  s.path = GlobalPath(std::move(w));
  s.planner.sampler.samples = samples;
  s.sim.timeout_s = 12.0;
  s.supervisor.stall_time_s = 6.0;
  return s;
}

}  // namespace omnidwa::test
