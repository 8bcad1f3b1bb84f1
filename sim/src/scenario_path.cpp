#include "omnidwa/sim/scenario_path.hpp"

#include <stdexcept>

#include "omnidwa/distance_field.hpp"
#include "omnidwa/global/path_planner.hpp"
#include "omnidwa/io/map_cache.hpp"

namespace omnidwa::sim {

void plan_scenario_path(ScenarioSpec& spec, const std::filesystem::path& cache_dir) {
  if (!spec.path_plan) return;
  const PathPlanSpec& pp = *spec.path_plan;
  const std::string where = "scenario '" + spec.name + "'" + (spec.file.empty() ? "" : " (" + spec.file.string() + ")");
  global::GlobalPlannerParams gp;
  if (!global::parse_planner_kind(pp.planner, &gp.planner))
    throw std::runtime_error(where + ": path.plan.planner: unknown planner '" + pp.planner + "'");
  gp.time_s = pp.time_s;
  gp.iterations = pp.iterations;
  gp.seed = spec.seed;
  gp.bounds_lo_W = pp.start.p_W.cwiseMin(pp.goal.p_W) - Vec3::Constant(pp.margin_m);
  gp.bounds_hi_W = pp.start.p_W.cwiseMax(pp.goal.p_W) + Vec3::Constant(pp.margin_m);
  std::vector<Vec3> points;
  if (!spec.world.known_meshes.empty())
    points = io::build_static_map_entries(spec.world.known_meshes, spec.map, {cache_dir, !cache_dir.empty() && spec.map_cache});
  const Vec3 center = 0.5 * (gp.bounds_lo_W + gp.bounds_hi_W);
  DistanceFieldParams df;
  df.cell_m = 0.1;
  df.half_extent_m = 0.5 * (gp.bounds_hi_W - gp.bounds_lo_W).maxCoeff() + 1.0;
  df.clip_to_box = true;
  const FieldBackedMap map(std::move(points), center, df);
  const global::PathPlanResult r = global::plan_path(spec.vehicle, map, nullptr, pp.start, pp.goal, gp);
  if (!r.ok()) throw std::runtime_error(where + ": path.plan: " + r.message);
  spec.path = GlobalPath(r.waypoints);
}

}  // namespace omnidwa::sim
