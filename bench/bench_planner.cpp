// Full 6D-DWA cycle: samples x obstacle points x backend x scene, one thread unless stated.
// Run: build/bin/omnidwa_bench_planner --benchmark_filter=... (see docs/performance.md).
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "omnidwa/distance_field.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa/experiments/bench_scenes.hpp"

using namespace omnidwa;

namespace {

struct Prepared {
  experiments::BenchScene scene;
  std::unique_ptr<DistanceQuery> map;
  std::unique_ptr<KdTreeMap> unknown;
};

// Scenes are cached: building a distance field of 100k points takes a while.
const Prepared& prepared(experiments::SceneKind kind, std::size_t points, bool field) {
  static std::map<std::tuple<int, std::size_t, bool>, std::unique_ptr<Prepared>> cache;
  auto& slot = cache[{static_cast<int>(kind), points, field}];
  if (!slot) {
    slot = std::make_unique<Prepared>();
    slot->scene = experiments::make_bench_scene(kind, points);
    const Vec3 c = slot->scene.state.T_W_B.p_W;
    if (field) slot->map = std::make_unique<FieldBackedMap>(slot->scene.static_points_W, c, DistanceFieldParams{0.05, 4.0});
    else slot->map = std::make_unique<KdTreeMap>(slot->scene.static_points_W);
    slot->unknown = std::make_unique<KdTreeMap>(slot->scene.unknown_points_W);
  }
  return *slot;
}

// Args: samples, obstacle points, backend (0 kdtree paper-faithful: per-sphere queries, plain
// C_path, no pruning; 1 distance field with the planner's defaults: both collision early-outs,
// path grid, cost-bound pruning), scene (0 room, 1 clutter), threads.
// warm = false (BM_PlanningCycle): the planner is reset before every measured cycle, the first
// cycle of a flight. warm = true (BM_PlanningCycleWarm): it keeps its previous best command from
// cycle to cycle, as in flight, so the cost-bound pruning starts from a good bound.
void run_cycles(benchmark::State& st, bool warm) {
  const int samples = static_cast<int>(st.range(0));
  const auto points = static_cast<std::size_t>(st.range(1));
  const bool field = st.range(2) == 1;
  const auto kind = st.range(3) == 0 ? experiments::SceneKind::Room : experiments::SceneKind::Clutter;
  const Prepared& p = prepared(kind, points, field);
  PlannerConfig c;
  c.sampler.samples = samples;
  c.threads = static_cast<int>(st.range(4));
  c.agile = {40, 20, 30, 10, 1, 10};  // all six terms on (O_u is non-empty: Agile mode)
  if (!field) c = c.paper_faithful();
  Planner planner(experiments::bench_vehicle(), c);
  Rng rng(1);
  PlanResult r;
  const Obstacles obstacles{p.map.get(), p.unknown.get()};
  for (int k = 0; k < (warm ? 3 : 1); ++k) planner.plan(p.scene.state, p.scene.path, obstacles, rng, r);
  for (auto _ : st) {
    if (!warm) planner.reset();
    planner.plan(p.scene.state, p.scene.path, obstacles, rng, r);
    benchmark::DoNotOptimize(r.command);
  }
  st.counters["feasible"] = static_cast<double>(r.counts.feasible);
  st.counters["rejected"] = static_cast<double>(r.counts.rejected_static + r.counts.rejected_unknown +
                                                r.counts.rejected_tilt + r.counts.rejected_unobserved);
  st.counters["pruned"] = static_cast<double>(r.counts.pruned);
  st.SetLabel(std::string(experiments::to_string(kind)) + (field ? "/distance-field" : "/kdtree") + (warm ? "/warm" : ""));
}

void BM_PlanningCycle(benchmark::State& st) { run_cycles(st, false); }
void BM_PlanningCycleWarm(benchmark::State& st) { run_cycles(st, true); }

void warm_grid(benchmark::internal::Benchmark* b) {
  for (int scene : {0, 1})
    for (int backend : {0, 1})
      for (int points : {54, 100000}) b->Args({20000, points, backend, scene, 1});
}

void grid(benchmark::internal::Benchmark* b) {
  for (int scene : {0, 1})
    for (int backend : {0, 1})
      for (int samples : {1000, 5000, 20000, 100000})
        for (int points : {54, 1000, 10000, 100000}) b->Args({samples, points, backend, scene, 1});
  for (int threads : {1, 2}) b->Args({20000, 100000, 1, 0, threads});
}

}  // namespace

BENCHMARK(BM_PlanningCycle)->Apply(grid)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PlanningCycleWarm)->Apply(warm_grid)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
