// The global planner (issue 14) on the default world between the default path's ends:
// per planner, the time of one plan_path at the default budget (time_s 1 s, 4000 iterations),
// with the budget, the iterations run and the path length as counters.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "omnidwa/distance_field.hpp"
#include "omnidwa/global/path_planner.hpp"
#include "omnidwa/io/map_cache.hpp"
#include "omnidwa/sim/scenario_io.hpp"

namespace {

using namespace omnidwa;

struct World {
  sim::ScenarioSpec spec;
  std::unique_ptr<FieldBackedMap> map;
  global::GlobalPlannerParams params;
  Pose start, goal;
};

World& world() {
  static World w = [] {
    World x;
    x.spec = sim::load_scenario(std::filesystem::path(OMNIDWA_SOURCE_DIR) / "scenarios/default.yaml");
    const auto& wp = x.spec.path.waypoints();
    x.start = {wp.front().p_W, wp.front().q_W_B};
    x.goal = {wp.back().p_W, wp.back().q_W_B};
    x.params.bounds_lo_W = x.start.p_W.cwiseMin(x.goal.p_W) - Vec3::Constant(3.0);
    x.params.bounds_hi_W = x.start.p_W.cwiseMax(x.goal.p_W) + Vec3::Constant(3.0);
    DistanceFieldParams df;
    df.cell_m = 0.1;
    df.half_extent_m = 0.5 * (x.params.bounds_hi_W - x.params.bounds_lo_W).maxCoeff() + 1.0;
    df.clip_to_box = true;
    x.map = std::make_unique<FieldBackedMap>(io::build_static_map_entries(x.spec.world.known_meshes, x.spec.map, {}),
                                             0.5 * (x.params.bounds_lo_W + x.params.bounds_hi_W), df);
    return x;
  }();
  return w;
}

void BM_PlanPath(benchmark::State& state) {
  World& w = world();
  global::GlobalPlannerParams p = w.params;
  p.planner = static_cast<global::PlannerKind>(state.range(0));
  global::PathPlanResult r;
  for (auto _ : state) {
    r = global::plan_path(w.spec.vehicle, *w.map, nullptr, w.start, w.goal, p);
    benchmark::DoNotOptimize(r.waypoints.data());  // (DoNotOptimize on the double lvalue clobbered it)
  }
  state.SetLabel(std::string(global::to_string(p.planner)) + (r.ok() ? "" : " FAILED: " + r.message));
  state.counters["budget_s"] = p.time_s;
  state.counters["iterations"] = r.iterations;
  state.counters["path_length_m"] = r.length_m;
  state.counters["straight_m"] = (w.goal.p_W - w.start.p_W).norm();
  state.counters["budget_hit"] = r.budget_hit;
}
BENCHMARK(BM_PlanPath)
    ->Arg(static_cast<int>(global::PlannerKind::RrtStar))
    ->Arg(static_cast<int>(global::PlannerKind::InformedRrtStar))
    ->Arg(static_cast<int>(global::PlannerKind::BitStar))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
