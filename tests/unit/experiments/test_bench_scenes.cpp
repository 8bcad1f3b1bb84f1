// Benchmark scenes (omnidwa/experiments/bench_scenes.hpp): the benchmark vehicle is the
// shared omnicopter, and scenes are deterministic with the promised point counts.
#include <gtest/gtest.h>

#include <cmath>

#include "omnidwa/distance_field.hpp"
#include "omnidwa/experiments/bench_scenes.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa/sim/omnicopter.hpp"
#include "omnidwa_test_planner.hpp"

using namespace omnidwa;
using namespace omnidwa::experiments;
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {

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

// The hard-case scene (issue 16): a rendered frame of the box gives O_u near the requested
// count, every O_u point lies on the box's surface (within half a voxel diagonal), and the box
// lies within 1-2 m ahead.
TEST(BenchScenes, CameraBoxSceneHasTheRequestedUnknownCount) {
  for (std::size_t n : {200u, 1000u}) {
    const CameraBoxScene c = make_camera_box_scene(n, 500, 160, 120);
    const auto& u = c.scene.unknown_points_W;
    EXPECT_NEAR(static_cast<double>(u.size()), static_cast<double>(n), 0.1 * n) << n;
    EXPECT_EQ(c.frame.camera.width_px, 160);
    EXPECT_GT(c.frame.points_W.size(), u.size());
    const Pose& T = c.scene.state.T_W_B;
    for (const Vec3& p : u) {
      const Vec3 b = T.q_W_B.conjugate() * (p - T.transform(Vec3(1.5, 0.25, 0.0)));  // box frame
      const Vec3 h(0.5, 0.6, 0.7);
      EXPECT_LE((b.cwiseAbs() - h).maxCoeff(), 1e-9 + 0.5 * c.voxel_size_m * std::sqrt(3.0)) << n;
      EXPECT_GE((b.cwiseAbs() - h).maxCoeff(), -0.5 * c.voxel_size_m * std::sqrt(3.0) - 1e-9) << n;
    }
  }
}

// The fast options (issue 16: unknown_linear_scan, unknown_terms_first, the fine bound, on by
// default) decide exactly as the paper-faithful evaluation (KD-tree static map, per-sphere
// eq. 1, no pruning) and as the plain evaluation, on the hard cases (O_u of about 200, 1,000
// and 5,000 points from the rendered box, horizons 1 s and 2 s), over three cycles, on 1 and 2
// threads, best-first and one-pass; and with them off the planner decides as before (same command as the faithful
// evaluation with them off).
TEST(BenchScenes, HardCasesDecideExactlyAsTheFaithfulEvaluation) {
  std::size_t pruned = 0, rejected_unknown = 0, full_fast = 0, full_before = 0;
  for (std::size_t n : {200u, 1000u, 5000u}) {
    const CameraBoxScene cs = make_camera_box_scene(n, 2000, 320, 240);
    const BenchScene& sc = cs.scene;
    ASSERT_GT(sc.unknown_points_W.size(), 150u);
    const FieldBackedMap field(sc.static_points_W, sc.state.T_W_B.p_W, DistanceFieldParams{0.05, 4.0});
    const KdTreeMap kd(sc.static_points_W);
    const KdTreeMap unknown(sc.unknown_points_W);
    for (double H : {1.0, 2.0}) {
      PlannerConfig fast;
      fast.sampler.samples = 4000;  // enough that pass 2 passes 64 samples (the fine bound is built)
      fast.horizon_s = H;
      fast.poses_per_rollout = static_cast<int>(10 * H);
      PlannerConfig two = fast;
      two.threads = 2;
      PlannerConfig plain = fast;
      plain.prune_by_cost_bound = false;
      PlannerConfig chunked = fast;  // one-pass pruning: builds the fine bound at once
      chunked.best_first = false;
      PlannerConfig before = fast;
      before.unknown_linear_scan = false;
      before.unknown_terms_first = false;
      const PlannerConfig faithful = fast.paper_faithful(), faithful_before = before.paper_faithful();
      EXPECT_TRUE(faithful.unknown_linear_scan);  // the terms' summation order is shared
      const VehicleModel v = bench_camera_vehicle();
      Planner pf(v, fast), p2(v, two), pp(v, plain), pa(v, faithful), pb(v, before), pab(v, faithful_before), pc(v, chunked);
      Rng r1(3), r2(3), r3(3), r4(3), r5(3), r6(3), r7(3);
      VehicleState s = sc.state;
      for (int cycle = 0; cycle < 3; ++cycle) {
        const auto a = pf.plan(s, sc.path, {&field, &unknown}, r1);
        const auto b = p2.plan(s, sc.path, {&field, &unknown}, r2);
        const auto c = pp.plan(s, sc.path, {&field, &unknown}, r3);
        const auto d = pa.plan(s, sc.path, {&kd, &unknown}, r4);
        const auto e = pb.plan(s, sc.path, {&field, &unknown}, r5);
        const auto f = pab.plan(s, sc.path, {&kd, &unknown}, r6);
        const auto h = pc.plan(s, sc.path, {&field, &unknown}, r7);
        const int id = static_cast<int>(n * 10 + H);
        ASSERT_EQ(a.mode, PlannerMode::Agile);
        test::expect_same_decision(a, b, id);
        test::expect_same_decision(a, c, id);
        test::expect_same_decision(a, d, id);
        test::expect_same_decision(e, f, id);
        test::expect_same_decision(a, h, id);
        ASSERT_EQ(a.best_index, e.best_index) << id;  // the summation order moves no decision here
        EXPECT_EQ(c.counts.pruned, 0u);
        pruned += a.counts.pruned;
        full_fast += a.counts.evaluated - a.counts.pruned;
        full_before += e.counts.evaluated - e.counts.pruned;
        rejected_unknown += c.counts.rejected_unknown;
        if (a.status == PlanStatus::Ok) s.T_W_B = a.best_rollout[1], s.twist_B = a.command;
      }
    }
  }
  EXPECT_GT(pruned, 3u * 2 * 3 * 4000 / 2);  // pruning did most of the work
  EXPECT_GT(rejected_unknown, 100u);         // and O_u rejected rollouts (eq. 1)
  EXPECT_LT(2 * full_fast, full_before);     // the new options are in play: far fewer rollouts in full
}
}  // namespace OMNIDWA_UNITY_ID
