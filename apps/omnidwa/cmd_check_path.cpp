// `omnidwa check-path SCENARIO [--set K=V]... [--step M] [--json]`: the scenario's global path
// against its static map, before flying it: the clearance of the planner's inflated sphere
// model at poses along the path, the first pose in collision and the narrowest point.
// Exit status: 0 collision-free, 2 some pose in collision, 1 error.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <iostream>
#include <memory>

#include "command.hpp"
#include "omnidwa/io/json.hpp"
#include "omnidwa/io/map_cache.hpp"
#include "omnidwa/sim/path_check.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "scenario_options.hpp"

namespace omnidwa::cli {
namespace {

struct CheckPathArgs {
  std::string scenario;
  std::vector<std::string> sets;
  double step_m = 0.05;
  std::string cache_dir;
  bool no_cache = false;
  bool json = false;
};

int check(const CheckPathArgs& a) {
  if (!(a.step_m > 0.0)) throw std::runtime_error("check-path: --step must be > 0");
  const sim::ScenarioSpec spec = sim::load_scenario(a.scenario, a.sets);  // plans `path: {plan}` too
  const std::filesystem::path cache =
      a.no_cache ? std::filesystem::path() : a.cache_dir.empty() ? io::default_cache_dir() : std::filesystem::path(a.cache_dir);
  const sim::PathCheckResult r = sim::check_scenario_path(spec, cache, a.step_m);
  if (a.json) {
    io::Json j = sim::path_check_json(r);
    j.set("scenario", spec.name);
    j.set("inflation_m", spec.vehicle.inflation_m);
    std::cout << j.dump(2) << "\n";
  } else {
    fmt::print("omnidwa check-path: scenario '{}' ({}), path {:.2f} m, {} poses every {} m, static map {} points, "
               "inflation {} m\n",
               spec.name, a.scenario, r.path_length_m, r.poses, r.step_m, r.map_points, spec.vehicle.inflation_m);
    if (!r.narrowest) {
      fmt::print("  no static map (no known meshes): nothing to check\n");
    } else {
      fmt::print("  narrowest point:   {}\n", sim::describe(*r.narrowest));
      if (r.first_collision)
        fmt::print("  first collision:   {}\n  COLLISION: {} of {} poses in collision with the static map\n",
                   sim::describe(*r.first_collision), r.poses_in_collision, r.poses);
      else
        fmt::print("  collision-free: every pose keeps its inflated spheres clear of the static map\n");
    }
  }
  return r.collision_free() ? 0 : 2;
}

Registrar reg_check_path{{"check-path",
               "Check a scenario's global path against its static map before flying it: clearance of the inflated "
               "sphere model along the path, first pose in collision, narrowest point (exit 2 on a collision)",
               [](CLI::App& sub) -> std::function<int()> {
                 auto a = std::make_shared<CheckPathArgs>();
                 sub.add_option("scenario", a->scenario, "Scenario YAML file")->required();
                 add_set_option(sub, a->sets);
                 sub.add_option("--step", a->step_m, "Spacing of the checked poses along the path [m]")->capture_default_str();
                 sub.add_option("--cache-dir", a->cache_dir, "Static-map cache folder");
                 sub.add_flag("--no-cache", a->no_cache, "Do not read or write the static-map cache");
                 sub.add_flag("--json", a->json, "Print the result as JSON and nothing else");
                 return [a] { return check(*a); };
               }}};

}  // namespace
}  // namespace omnidwa::cli
