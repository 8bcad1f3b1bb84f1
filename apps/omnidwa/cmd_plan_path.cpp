// `omnidwa plan-path [SCENARIO] [--world STL...] --start X Y Z [YAW_DEG] --goal X Y Z [YAW_DEG]`:
// a global path by OMPL (RRT*, Informed RRT*, BIT*; omnidwa::global) over the static map, written
// as a path file the scenario format reads (`path: {file: OUT}`). Issue 14, docs/global-planning.md.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "command.hpp"
#include "paths.hpp"
#include "scenario_options.hpp"
#include "omnidwa/distance_field.hpp"
#include "omnidwa/global/path_planner.hpp"
#include "omnidwa/io/map_cache.hpp"
#include "omnidwa/sim/scenario_io.hpp"

namespace {

namespace fs = std::filesystem;
using omnidwa::Pose;
using omnidwa::Quat;
using omnidwa::Vec3;

struct PlanPathOptions {
  std::string scenario;
  std::vector<fs::path> world;
  std::vector<double> start, goal;
  std::string planner = "bitstar";
  double time_s = 1.0;
  int iterations = 4000;
  std::uint64_t seed = 1;
  double margin_m = 3.0;
  double spacing_m = 0.1;
  fs::path out;
  std::vector<std::string> sets;
};

Pose pose_from(const std::vector<double>& v, const char* what) {
  if (v.size() != 3 && v.size() != 4) throw std::runtime_error(std::string("--") + what + " takes X Y Z [YAW_DEG]");
  for (double x : v)
    if (!std::isfinite(x)) throw std::runtime_error(std::string("--") + what + ": values must be finite");
  const double yaw = v.size() == 4 ? v[3] * omnidwa::kPi / 180.0 : 0.0;
  return {Vec3(v[0], v[1], v[2]), Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()))};
}

void write_path(const fs::path& out, const std::vector<omnidwa::Waypoint>& w, const std::string& header) {
  const fs::path tmp = out.string() + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
    const bool csv = out.extension() == ".csv";
    f << "# " << header << "\n";
    if (!csv) f << "waypoints:\n";
    for (const auto& p : w) {
      const auto& q = p.q_W_B;
      if (csv)
        f << fmt::format("{:.6f},{:.6f},{:.6f},{:.9f},{:.9f},{:.9f},{:.9f}\n", p.p_W.x(), p.p_W.y(), p.p_W.z(), q.w(), q.x(), q.y(), q.z());
      else
        f << fmt::format("  - {{position: [{:.6f}, {:.6f}, {:.6f}], orientation: [{:.9f}, {:.9f}, {:.9f}, {:.9f}]}}\n", p.p_W.x(),
                         p.p_W.y(), p.p_W.z(), q.w(), q.x(), q.y(), q.z());
    }
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, out);  // never a half-written path file
}

std::function<int()> setup_plan_path(CLI::App& sub) {
  auto o = std::make_shared<PlanPathOptions>();
  sub.add_option("scenario", o->scenario, "scenario file: its vehicle, known meshes, map settings and path ends (default: scenarios/default.yaml)");
  sub.add_option("--world", o->world, "mesh files of the static map instead of the scenario's known meshes");
  sub.add_option("--start", o->start, "start X Y Z [YAW_DEG] (default: the scenario path's first waypoint)")->expected(3, 4);
  sub.add_option("--goal", o->goal, "goal X Y Z [YAW_DEG] (default: the scenario path's last waypoint)")->expected(3, 4);
  sub.add_option("--planner", o->planner, "rrtstar | informed_rrtstar | bitstar")->capture_default_str();
  sub.add_option("--time", o->time_s, "time budget [s] (a wall-clock cap on top of --iterations)")->capture_default_str();
  sub.add_option("--iterations", o->iterations, "the planner's iterations (the deterministic stop)")->capture_default_str();
  sub.add_option("--seed", o->seed, "seed of the planner's sampling")->capture_default_str();
  sub.add_option("--margin", o->margin_m, "search box: the start and goal's bounding box grown by this [m]")->capture_default_str();
  sub.add_option("--spacing", o->spacing_m, "waypoint spacing of the dense path [m]")->capture_default_str();
  sub.add_option("--out", o->out, "path file to write (.yaml or .csv; scenario `path: {file: OUT}`)")->required();
  omnidwa::cli::add_set_option(sub, o->sets);
  return [o]() -> int {
    namespace global = omnidwa::global;
    const auto wall0 = std::chrono::steady_clock::now();
    const fs::path file = o->scenario.empty() ? omnidwa::cli::default_scenario_path() : fs::path(o->scenario);
    omnidwa::sim::ScenarioSpec spec = omnidwa::sim::load_scenario(file, o->sets);
    Pose start, goal;
    if (spec.path_plan) start = spec.path_plan->start, goal = spec.path_plan->goal;
    if (!spec.path.empty()) {
      const auto& w = spec.path.waypoints();
      start = {w.front().p_W, w.front().q_W_B};
      goal = {w.back().p_W, w.back().q_W_B};
    }
    if (!o->start.empty()) start = pose_from(o->start, "start");
    if (!o->goal.empty()) goal = pose_from(o->goal, "goal");
    global::GlobalPlannerParams gp;
    if (!global::parse_planner_kind(o->planner, &gp.planner))
      throw std::runtime_error("--planner must be rrtstar, informed_rrtstar or bitstar, got '" + o->planner + "'");
    gp.time_s = o->time_s;
    gp.iterations = o->iterations;
    gp.seed = o->seed;
    gp.spacing_m = o->spacing_m;
    if (!(o->margin_m > 0)) throw std::runtime_error("--margin must be > 0");
    gp.bounds_lo_W = start.p_W.cwiseMin(goal.p_W) - Vec3::Constant(o->margin_m);
    gp.bounds_hi_W = start.p_W.cwiseMax(goal.p_W) + Vec3::Constant(o->margin_m);
    const std::vector<omnidwa::io::MeshEntry> meshes =
        o->world.empty() ? spec.world.known_meshes : std::vector<omnidwa::io::MeshEntry>(o->world.begin(), o->world.end());
    std::vector<Vec3> points;
    if (!meshes.empty()) points = omnidwa::io::build_static_map_entries(meshes, spec.map, {omnidwa::io::default_cache_dir(), spec.map_cache});
    omnidwa::DistanceFieldParams df;
    df.cell_m = 0.1;
    df.half_extent_m = 0.5 * (gp.bounds_hi_W - gp.bounds_lo_W).maxCoeff() + 1.0;
    df.clip_to_box = true;
    const omnidwa::FieldBackedMap map(std::move(points), 0.5 * (gp.bounds_lo_W + gp.bounds_hi_W), df);
    const global::PathPlanResult r = global::plan_path(spec.vehicle, map, nullptr, start, goal, gp);
    if (!r.ok()) throw std::runtime_error(std::string("plan-path: ") + global::to_string(r.status) + ": " + r.message);
    const std::string header = fmt::format("omnidwa plan-path: {} (seed {}, {} iterations, budget {} s), {:.3f} m, {} waypoints",
                                           global::to_string(gp.planner), gp.seed, r.iterations, gp.time_s, r.length_m,
                                           r.waypoints.size());
    write_path(o->out, r.waypoints, header);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    fmt::print("planner:     {} (seed {})\n", global::to_string(gp.planner), gp.seed);
    fmt::print("budget:      {} s, {} iterations (ran {}{})\n", gp.time_s, gp.iterations, r.iterations,
               r.budget_hit ? ", stopped by the time budget" : "");
    fmt::print("search time: {:.3f} s (total with the map: {:.3f} s)\n", r.time_s, wall);
    fmt::print("length:      {:.3f} m (planner's raw path {:.3f} m, straight {:.3f} m){}\n", r.length_m, r.raw_length_m,
               (goal.p_W - start.p_W).norm(), r.smoothed ? ", smoothed" : "");
    fmt::print("waypoints:   {} -> {}\n", r.waypoints.size(), o->out.string());
    return 0;
  };
}

const omnidwa::cli::Registrar reg_plan_path{{"plan-path", "plan a collision-free 6-D path with OMPL (RRT*, Informed RRT*, BIT*) and write a path file", setup_plan_path}};

}  // namespace
