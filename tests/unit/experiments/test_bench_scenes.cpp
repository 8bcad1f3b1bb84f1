// Benchmark scenes (omnidwa/experiments/bench_scenes.hpp): the benchmark vehicle is the
// shared omnicopter, and scenes are deterministic with the promised point counts.
#include <gtest/gtest.h>

#include "omnidwa/experiments/bench_scenes.hpp"
#include "omnidwa/sim/omnicopter.hpp"

using namespace omnidwa;
using namespace omnidwa::experiments;

TEST(BenchScenes, VehicleIsTheSharedOmnicopter) {
  const VehicleModel v = bench_vehicle();
  const auto spheres = sim::omnicopter::planner_spheres();
  ASSERT_EQ(v.spheres.size(), spheres.size());
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    EXPECT_EQ(v.spheres[i].center_B, spheres[i].center_B) << "sphere " << i;
    EXPECT_EQ(v.spheres[i].radius_m, spheres[i].radius_m) << "sphere " << i;
  }
  EXPECT_EQ(v.inflation_m, sim::omnicopter::kInflation_m);
  EXPECT_TRUE(v.validate().empty());
}

TEST(BenchScenes, DeterministicWithTheRequestedPointCount) {
  for (SceneKind kind : {SceneKind::Room, SceneKind::Clutter}) {
    const BenchScene a = make_bench_scene(kind, 500, 7);
    const BenchScene b = make_bench_scene(kind, 500, 7);
    ASSERT_EQ(a.static_points_W.size(), 500u) << to_string(kind);
    EXPECT_EQ(a.static_points_W, b.static_points_W) << to_string(kind);
    EXPECT_EQ(a.unknown_points_W, b.unknown_points_W) << to_string(kind);
    for (const Vec3& p : a.static_points_W) EXPECT_GE((p - a.state.T_W_B.p_W).norm(), 0.9);
  }
  EXPECT_TRUE(make_bench_scene(SceneKind::Room, 0).static_points_W.empty());
}
