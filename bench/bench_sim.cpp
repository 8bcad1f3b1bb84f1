// Simulator costs: a depth-camera frame (160 x 120) in a ~100k-triangle world, one
// ground-truth check, one simulated second of ground truth with and without conservative
// skipping, one physics second of the vehicle.
#include <benchmark/benchmark.h>

#include "omnidwa/mesh.hpp"
#include "omnidwa/sim/depth_camera.hpp"
#include "omnidwa/sim/ground_truth.hpp"
#include "omnidwa/sim/vehicle_sim.hpp"
#include "omnidwa/sim/world.hpp"

using namespace omnidwa;

namespace {

// A room (8 x 8 x 4 m) whose six faces are tessellated into a grid of triangles:
// 6 faces x 2 x 130 x 65 = 101,400 triangles.
TriangleMesh tessellated_room() {
  TriangleMesh m;
  const int n = 130, k = 65;
  auto face = [&](const Vec3& o, const Vec3& du, const Vec3& dv) {
    const auto base = static_cast<std::uint32_t>(m.vertices_W.size());
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= k; ++j) m.vertices_W.push_back(o + du * (double(i) / n) + dv * (double(j) / k));
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < k; ++j) {
        const std::uint32_t a = base + i * (k + 1) + j, b = a + (k + 1);
        m.triangles.push_back({a, b, a + 1});
        m.triangles.push_back({a + 1, b, b + 1});
      }
  };
  const Vec3 lo(-4, -4, 0);
  face(lo, Vec3(8, 0, 0), Vec3(0, 8, 0));
  face(lo + Vec3(0, 0, 4), Vec3(8, 0, 0), Vec3(0, 8, 0));
  face(lo, Vec3(8, 0, 0), Vec3(0, 0, 4));
  face(lo + Vec3(0, 8, 0), Vec3(8, 0, 0), Vec3(0, 0, 4));
  face(lo, Vec3(0, 8, 0), Vec3(0, 0, 4));
  face(lo + Vec3(8, 0, 0), Vec3(0, 8, 0), Vec3(0, 0, 4));
  return m;
}

void BM_DepthCameraFrame(benchmark::State& st) {
  sim::World world;
  world.add_static_mesh(tessellated_room());
  sim::DepthCamera cam({}, world);
  Rng rng(1);
  std::vector<Vec3> pts;
  const Pose T_W_C{Vec3(0, 0, 1.5), Quat(0.5, -0.5, 0.5, -0.5)};  // looking along +x
  for (auto _ : st) {
    cam.capture(T_W_C, rng, pts);
    benchmark::DoNotOptimize(pts.data());
  }
  st.counters["triangles"] = static_cast<double>(world.static_meshes()[0].mesh_W.size());
  st.counters["points"] = static_cast<double>(pts.size());
}
BENCHMARK(BM_DepthCameraFrame)->Unit(benchmark::kMillisecond);

void BM_GroundTruthCheck(benchmark::State& st) {
  sim::World world;
  world.add_static_mesh(tessellated_room());
  world.add_box(Vec3(1.2, 0, 1.5), Vec3(0.4, 0.4, 3));
  sim::GroundTruthChecker gt(sim::BodyGeometry::omnicopter_default(), world);
  const Pose T{Vec3(0, 0, 1.5), Quat::Identity()};
  for (auto _ : st) benchmark::DoNotOptimize(gt.check(T));
}
BENCHMARK(BM_GroundTruthCheck)->Unit(benchmark::kMicrosecond);

// One simulated second (1000 steps at 1 kHz) of ground truth along a scripted flight in the
// 101,400-triangle room with a pillar: 0.5 m/s along +x while yawing at 0.5 rad/s, window
// restarted every 200 steps (one planning cycle), as the scenario runner does.
// Arg 0: skip (0 = exact check every step, 1 = conservative skipping);
// Arg 1: 0 = open room (>= 1.3 m from everything), 1 = passing the pillar at ~0.15 m.
void BM_GroundTruthOneSimSecond(benchmark::State& st) {
  sim::World world;
  world.add_static_mesh(tessellated_room());
  world.add_box(Vec3(1.2, 0, 1.5), Vec3(0.4, 0.4, 3));
  sim::GroundTruthSkipParams skip;
  skip.enabled = st.range(0) != 0;
  sim::GroundTruthMonitor gt(sim::BodyGeometry::omnicopter_default(), world, 2.0, skip);
  const Vec3 p0 = st.range(1) != 0 ? Vec3(0.95, -0.9, 1.5) : Vec3(-1.5, -1.2, 1.5);
  const std::int64_t checks0 = gt.exact_checks();
  std::int64_t seconds = 0;
  for (auto _ : st) {
    for (int k = 0; k < 1000; ++k) {
      if (k % 200 == 0) gt.start_window();
      const double t = 1e-3 * k;
      world.advance_to(t);
      const Pose T{p0 + Vec3(0.5 * t, 0, 0), Quat(Eigen::AngleAxisd(0.5 * t, Vec3::UnitZ()))};
      benchmark::DoNotOptimize(gt.update(T));
    }
    ++seconds;
  }
  st.counters["exact_checks_per_s"] = seconds > 0 ? double(gt.exact_checks() - checks0) / double(seconds) : 0.0;
  st.counters["min_clearance_m"] = gt.min_m();
}
BENCHMARK(BM_GroundTruthOneSimSecond)
    ->ArgNames({"skip", "near"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

void BM_VehicleOneSecond(benchmark::State& st) {
  sim::VehicleSimulator v(sim::VehicleSimParams::omnicopter_default());
  v.reset({});
  v.set_command(Twist{Vec3(0.5, 0, 0), Vec3(0, 0, 0.2)});
  for (auto _ : st) v.advance(1.0);
}
BENCHMARK(BM_VehicleOneSecond)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
