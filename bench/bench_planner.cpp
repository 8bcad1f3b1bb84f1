// Full 6D-DWA cycle: samples x obstacle points x backend x scene, one thread unless stated.
// Run: build/bin/omnidwa_bench_planner --benchmark_filter=... (see docs/performance.md).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>

#include "omnidwa/distance_field.hpp"
#include <sys/resource.h>

#include <random>

#include "omnidwa/mesh.hpp"
#include "omnidwa/mesh_sampling.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa/triangle_voxeliser.hpp"
#include "omnidwa/unknown_obstacles.hpp"
#include "omnidwa/voxel_grid.hpp"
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

// The hard case (issue 16): Agile weights, O_u from a rendered depth frame of a box ahead
// (experiments::make_camera_box_scene), 10,000 static points on the room's walls.
// Args: samples, O_u points (about), horizon [s] (K = 10 poses per second), variant (0 paper-faithful,
// 1 the defaults with the options of issue 16 off, i.e. the code before them, 2 the defaults), cold (1: a new planner for every measured cycle, the first cycle of
// a flight; 0: warm, the previous best carried over). Counters p50_ms, p99_ms: of the measured cycles.
const experiments::CameraBoxScene& camera_scene(std::size_t unknown) {
  static std::map<std::size_t, std::unique_ptr<experiments::CameraBoxScene>> cache;
  auto& slot = cache[unknown];
  if (!slot) slot = std::make_unique<experiments::CameraBoxScene>(experiments::make_camera_box_scene(unknown));
  return *slot;
}

PlannerConfig camera_config(int samples, double horizon_s, int variant) {
  PlannerConfig c;
  c.sampler.samples = samples;
  c.horizon_s = horizon_s;
  c.poses_per_rollout = static_cast<int>(std::lround(10 * horizon_s));
  if (variant == 3) c.unknown_fine_bound_groups = 0;
  if (variant <= 1) {  // the options of issue 16 off: the code before them
    c.unknown_linear_scan = false;
    c.unknown_terms_first = false;
  }
  if (variant == 0) c = c.paper_faithful();
  return c;
}

void BM_AgileCameraCycle(benchmark::State& st) {
  const int samples = static_cast<int>(st.range(0));
  const auto& cs = camera_scene(static_cast<std::size_t>(st.range(1)));
  const double horizon = static_cast<double>(st.range(2));
  const int variant = static_cast<int>(st.range(3));
  const bool cold = st.range(4) == 1;
  const auto& scene = cs.scene;
  static std::map<int, std::unique_ptr<DistanceQuery>> maps;  // 0 kdtree, 1 field
  const int field = variant == 0 ? 0 : 1;  // the static map: KD-tree (faithful) or distance field
  if (!maps[field]) {
    if (field) maps[field] = std::make_unique<FieldBackedMap>(scene.static_points_W, scene.state.T_W_B.p_W, DistanceFieldParams{0.05, 4.0});
    else maps[field] = std::make_unique<KdTreeMap>(scene.static_points_W);
  }
  const KdTreeMap unknown(scene.unknown_points_W);
  const Obstacles obstacles{maps[field].get(), &unknown};
  const PlannerConfig c = camera_config(samples, horizon, variant);
  const VehicleModel v = experiments::bench_camera_vehicle();
  auto planner = std::make_unique<Planner>(v, c);
  Rng rng(1);
  PlanResult r;
  if (!cold)
    for (int k = 0; k < 3; ++k) planner->plan(scene.state, scene.path, obstacles, rng, r);
  std::vector<double> ms;
  for (auto _ : st) {
    if (cold) {
      st.PauseTiming();
      planner = std::make_unique<Planner>(v, c);
      rng = Rng(1);
      st.ResumeTiming();
    }
    const auto t0 = std::chrono::steady_clock::now();
    planner->plan(scene.state, scene.path, obstacles, rng, r);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    benchmark::DoNotOptimize(r.command);
  }
  std::sort(ms.begin(), ms.end());
  st.counters["p50_ms"] = ms[ms.size() / 2];
  st.counters["p99_ms"] = ms[std::min(ms.size() - 1, static_cast<std::size_t>(std::ceil(0.99 * ms.size())) - 1)];
  st.counters["O_u"] = static_cast<double>(scene.unknown_points_W.size());
  st.counters["full"] = static_cast<double>(r.counts.evaluated - r.counts.pruned);
  st.counters["pruned"] = static_cast<double>(r.counts.pruned);
  st.counters["rej_u"] = static_cast<double>(r.counts.rejected_unknown);
  st.SetLabel(std::string(variant == 0 ? "faithful" : variant == 1 ? "before" : variant == 2 ? "defaults" : "no-fine-bound") + (cold ? "/cold" : "/warm") + "/" + to_string(r.mode));
}

void camera_grid(benchmark::internal::Benchmark* b) {
  for (int cold : {0, 1})
    for (int horizon : {1, 2})
      for (int unknown : {200, 1000, 5000})
        for (int variant : {0, 1, 2}) b->Args({20000, unknown, horizon, variant, cold});
  for (int unknown : {1000, 5000}) b->Args({20000, unknown, 1, 3, 0});  // without the fine bound
}

// Deliverable 4 of issue 16: one 640 x 480 depth frame into O_u (UnknownObstacleMap::integrate,
// the memory update included: Raycast clearing or the TTL, voxel centroids, static rejection
// against the whole static map as AutonomyStack does, the merge and the KD-tree rebuild).
// Args: memory (0 Ttl, 1 Raycast), room (0: the box alone, about 40 % of the pixels return;
// 1: the room's walls too, every pixel returns), voxel size [mm]. Each iteration integrates the
// same frame at a new stamp into a map that already holds it (the steady state of a hover).
void BM_DepthFrameIntoUnknown(benchmark::State& st) {
  static const experiments::CameraBoxScene cs = experiments::make_camera_box_scene(1000, 10000, 640, 480, true);
  static const KdTreeMap statics(cs.scene.static_points_W);
  const DepthFrame& frame = st.range(1) ? cs.frame_with_room : cs.frame;
  UnknownObstacleParams p;
  p.memory = st.range(0) ? ObstacleMemory::Raycast : ObstacleMemory::Ttl;
  p.voxel_size_m = static_cast<double>(st.range(2)) * 1e-3;
  UnknownObstacleMap map(p);
  double t = 0.0;
  map.integrate(frame, t, &statics);
  for (auto _ : st) {
    t += 1.0 / 30.0;
    benchmark::DoNotOptimize(map.integrate(frame, t, &statics));
  }
  st.counters["points"] = static_cast<double>(frame.points_W.size());
  st.counters["O_u"] = static_cast<double>(map.size());
  st.counters["frame_voxels"] = static_cast<double>(map.last_stats().frame_voxels);
  st.SetLabel(std::string(p.memory == ObstacleMemory::Raycast ? "raycast" : "ttl") + (st.range(1) ? "/room" : "/box"));
}

// The voxel filter alone on the same frame's points: voxelize() (sort by key and index, the
// algorithm integrate() used before issue 16) against VoxelAccumulator (hash, same centroids).
void BM_VoxelCentroids(benchmark::State& st) {
  static const experiments::CameraBoxScene cs = experiments::make_camera_box_scene(1000, 10000, 640, 480, true);
  const auto& pts = cs.frame_with_room.points_W;
  const double v = 0.1;
  VoxelAccumulator acc;
  for (auto _ : st) {
    if (st.range(0) == 0) {
      benchmark::DoNotOptimize(voxelize(pts, v));
    } else {
      acc.clear();
      for (const Vec3& p : pts) acc.add(voxel_key(p, v), p);
      benchmark::DoNotOptimize(acc.sorted().data());
    }
  }
  st.counters["points"] = static_cast<double>(pts.size());
  st.SetLabel(st.range(0) == 0 ? "sort (before)" : "hash");
}

// Deliverable 3 of issue 16: the static map O_obs from triangles. Scenes: 0 a house-type
// interior (15 x 15 x 3.6 m: floor, ceiling, outer and inner walls with door gaps, furniture:
// 71 boxes, 852 triangles), 1 a 100 x 100 m floor slab (12 triangles). Methods: 0 the paper's
// path as written (densify() of each mesh, all points in memory, voxelize()), 1 the same points
// streamed slab by slab (densify_and_voxelize, the default), 2 straight from the triangles
// (voxelize_triangles, map.from_triangles). spacing 0.05 m, voxels 0.1 m (the defaults).
// Counter peak_rss_MB: the process's peak so far (run one case per process to read it).
std::vector<TriangleMesh> bench_world(int scene) {
  std::vector<TriangleMesh> boxes;
  auto box = [&](double x0, double y0, double z0, double x1, double y1, double z1) {
    boxes.push_back(make_box(Vec3(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * (z0 + z1)), Vec3(x1 - x0, y1 - y0, z1 - z0)));
  };
  if (scene == 1) {
    box(-50, -50, -0.3, 50, 50, 0.0);
    return boxes;
  }
  const double L = 15.0, H = 3.6, t = 0.2;
  box(0, 0, -t, L, L, 0);      // floor
  box(0, 0, H, L, L, H + t);   // ceiling
  box(0, 0, 0, t, L, H), box(L - t, 0, 0, L, L, H), box(t, 0, 0, L - t, t, H), box(t, L - t, 0, L - t, L, H);
  // Inner walls on a 5 m grid, each with a 1 m door gap.
  for (double c : {5.0, 10.0}) {
    for (double s0 = t; s0 < L - t; s0 += 5.0) {
      const double s1 = std::min(s0 + 5.0, L - t), d = s0 + 2.0;
      box(c - 0.05, s0, 0, c + 0.05, d, H), box(c - 0.05, d + 1.0, 0, c + 0.05, s1, H);  // along y
      box(s0, c - 0.05, 0, d, c + 0.05, H), box(d + 1.0, c - 0.05, 0, s1, c + 0.05, H);  // along x
    }
  }
  std::mt19937_64 g(16);
  std::uniform_real_distribution<double> u(0, 1);
  while (boxes.size() < 71) {  // furniture
    const double x = 0.5 + u(g) * 13.5, y = 0.5 + u(g) * 13.5, w = 0.3 + u(g) * 1.2, d = 0.3 + u(g) * 0.8, h = 0.4 + u(g) * 1.6;
    box(x, y, 0, x + w, y + d, h);
  }
  return boxes;
}

void BM_StaticMap(benchmark::State& st) {
  const std::vector<TriangleMesh> world = bench_world(static_cast<int>(st.range(0)));
  TriangleMesh all;
  for (const auto& m : world) all.append(m);
  const std::vector<const TriangleMesh*> meshes{&all};
  const int method = static_cast<int>(st.range(1));
  std::size_t voxels = 0;
  for (auto _ : st) {
    std::vector<Vec3> out;
    if (method == 0) out = voxelize(densify(all, 0.05), 0.1);
    else if (method == 1) out = densify_and_voxelize(meshes, 0.05, 0.1);
    else out = voxelize_triangles(meshes, 0.1);
    voxels = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  st.counters["triangles"] = static_cast<double>(all.size());
  st.counters["voxels"] = static_cast<double>(voxels);
  st.counters["peak_rss_MB"] = static_cast<double>(ru.ru_maxrss) / 1024.0;
  st.SetLabel(std::string(st.range(0) ? "floor100m" : "house") + (method == 0 ? "/in-memory" : method == 1 ? "/streamed" : "/triangles"));
}

}  // namespace

BENCHMARK(BM_StaticMap)->ArgsProduct({{0, 1}, {0, 1, 2}})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime()->Iterations(1);
BENCHMARK(BM_DepthFrameIntoUnknown)
    ->Args({0, 0, 100})->Args({1, 0, 100})->Args({0, 1, 100})->Args({1, 1, 100})->Args({1, 1, 50})
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_VoxelCentroids)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_AgileCameraCycle)->Apply(camera_grid)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PlanningCycle)->Apply(grid)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PlanningCycleWarm)->Apply(warm_grid)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
