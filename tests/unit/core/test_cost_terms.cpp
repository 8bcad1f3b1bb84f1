#include <gtest/gtest.h>

#include "omnidwa/cost_terms.hpp"

#include <algorithm>
#include <cmath>
#include <random>

using namespace omnidwa;
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {

TEST(CostTerms, GoalIsEuclideanDistance) {
  // eq. 3: |(1,2,2) - 0| = 3
  EXPECT_DOUBLE_EQ(cost_goal(Vec3(1, 2, 2), Vec3::Zero()), 3.0);
}

TEST(CostTerms, PathIsMinDistanceOverPosesAndWindow) {
  GlobalPath path({{Vec3(0, 0, 0), Quat::Identity()}, {Vec3(2, 0, 0), Quat::Identity()},
                   {Vec3(2, 2, 0), Quat::Identity()}});
  RolloutBatch r;
  r.resize(1, 2);
  r.set_pose(0, 0, {Vec3(1, 0.5, 0), Quat::Identity()});  // 0.5 from segment 0
  r.set_pose(0, 1, {Vec3(1.7, 1, 0), Quat::Identity()});  // 0.3 from segment 1, 1.0 from segment 0
  // eq. 4 over both segments: min(0.5, 0.3) = 0.3; over segment 0 only: min(0.5, 1.0) = 0.5
  EXPECT_NEAR(cost_path(r, 0, path, 0, 2), 0.3, 1e-15);
  EXPECT_NEAR(cost_path(r, 0, path, 0, 1), 0.5, 1e-15);
}

TEST(CostTerms, HeadIsRotationAngle) {
  const Quat a(Eigen::AngleAxisd(0.4, Vec3::UnitZ()));
  // eq. 5: 2 acos(|cos(0.2)|) = 0.4; double cover: -q gives the same.
  EXPECT_NEAR(cost_head(Quat::Identity(), a), 0.4, 1e-12);
  const Quat neg(-a.w(), -a.x(), -a.y(), -a.z());
  EXPECT_NEAR(cost_head(Quat::Identity(), neg), 0.4, 1e-12);
  // Dot product rounding above 1 is clamped: no NaN.
  EXPECT_EQ(cost_head(a, a), 0.0);
}

TEST(CostTerms, LookIsOneMinusCosine) {
  // Camera along body x; vehicle yawed 90 deg -> camera points along world +y.
  const Quat yaw90(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
  // Look-ahead point straight along +y: cost 0; along +x: 1 - cos 90 = 1; along -y: 2.
  EXPECT_NEAR(cost_look(Vec3::Zero(), yaw90, Vec3::UnitX(), Vec3(0, 5, 0)), 0.0, 1e-15);
  EXPECT_NEAR(cost_look(Vec3::Zero(), yaw90, Vec3::UnitX(), Vec3(5, 0, 0)), 1.0, 1e-15);
  EXPECT_NEAR(cost_look(Vec3::Zero(), yaw90, Vec3::UnitX(), Vec3(0, -5, 0)), 2.0, 1e-15);
  // 45 deg: 1 - cos(pi/4) = 0.29289...
  EXPECT_NEAR(cost_look(Vec3::Zero(), Quat::Identity(), Vec3::UnitX(), Vec3(1, 1, 0)), 1.0 - std::sqrt(0.5), 1e-15);
}

TEST(CostTerms, ClearSumsInverseSquaresWithinField) {
  BruteForceMap ou({Vec3(1, 0, 0), Vec3(0, 2, 0), Vec3(0, 0, 3), Vec3(0.01, 0, 0)});
  // r_field 2.5: points at d = 1, 2 count, d = 3 does not; d = 0.01 is guarded to 0.05:
  // 1/1 + 1/4 + 1/0.0025 = 1 + 0.25 + 400 = 401.25
  EXPECT_NEAR(cost_clear(Vec3::Zero(), &ou, 2.5, 0.05), 401.25, 1e-9);
  EXPECT_EQ(cost_clear(Vec3::Zero(), nullptr, 2.5, 0.05), 0.0);
}

TEST(CostTerms, FaceUsesNearestUnknownPoint) {
  BruteForceMap ou({Vec3(0, 3, 0), Vec3(0, -1, 0)});
  // Nearest is (0,-1,0): camera along +x -> 1 - 0 = 1; yawed -90 deg -> camera along -y -> 0.
  EXPECT_NEAR(cost_face(Vec3::Zero(), Quat::Identity(), Vec3::UnitX(), &ou), 1.0, 1e-15);
  const Quat yawm90(Eigen::AngleAxisd(-M_PI / 2, Vec3::UnitZ()));
  EXPECT_NEAR(cost_face(Vec3::Zero(), yawm90, Vec3::UnitX(), &ou), 0.0, 1e-15);
  EXPECT_EQ(cost_face(Vec3::Zero(), Quat::Identity(), Vec3::UnitX(), nullptr), 0.0);
}

TEST(CostTerms, BatchInterfaceMatchesSingleForms) {
  auto terms = make_cost_terms();
  ASSERT_EQ(terms.size(), 6u);
  GlobalPath path({{Vec3(0, 0, 0), Quat::Identity()}, {Vec3(4, 0, 0), Quat::Identity()}});
  BruteForceMap ou({Vec3(1, 1, 0)});
  CostContext ctx;
  ctx.p_goal_W = Vec3(2, 0, 0);
  ctx.q_goal_W = Quat(Eigen::AngleAxisd(0.5, Vec3::UnitZ()));
  ctx.p_look_W = Vec3(3, 1, 0);
  ctx.path = &path;
  ctx.path_segment_first = 0;
  ctx.path_segment_last = 1;
  ctx.unknown = &ou;
  RolloutBatch r;
  r.resize(3, 2);
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t k = 0; k < 2; ++k)
      r.set_pose(i, k, {Vec3(0.5 * i + k, 0.2 * i, 0), Quat(Eigen::AngleAxisd(0.1 * i, Vec3::UnitZ()))});
  std::vector<std::uint32_t> idx{0, 2};
  for (const auto& t : terms) {
    std::vector<double> out(3, -1.0);
    t->score(ctx, r, idx, out);
    EXPECT_EQ(out[1], -1.0);  // not in indices: untouched
    const Pose e = r.end_pose(2);
    double expect = 0;
    switch (t->id()) {
      case CostTermId::Goal: expect = cost_goal(e.p_W, ctx.p_goal_W); break;
      case CostTermId::Path: expect = cost_path(r, 2, path, 0, 1); break;
      case CostTermId::Head: expect = cost_head(e.q_W_B, ctx.q_goal_W); break;
      case CostTermId::Look: expect = cost_look(e.p_W, e.q_W_B, ctx.camera_axis_B, ctx.p_look_W); break;
      case CostTermId::Clear: expect = cost_clear(e.p_W, &ou, ctx.field_radius_m, ctx.clearance_min_distance_m); break;
      case CostTermId::Face: expect = cost_face(e.p_W, e.q_W_B, ctx.camera_axis_B, &ou); break;
    }
    EXPECT_EQ(out[2], expect) << to_string(t->id());
  }
  // Weights: the paper's baseline 40/20/30/10/0/0.
  const auto w = CostWeights::standard_baseline();
  EXPECT_EQ(w[CostTermId::Goal], 40);
  EXPECT_EQ(w[CostTermId::Head], 30);
  EXPECT_EQ(w[CostTermId::Path], 20);
  EXPECT_EQ(w[CostTermId::Look], 10);
  EXPECT_EQ(CostWeights::agile_default().path, 0.0);
}

TEST(CostTerms, PathGridGivesTheSameCostBitForBit) {
  // A curved dense path; random rollouts around it; the grid-accelerated C_path must equal
  // the plain loop over the same window exactly.
  std::vector<Waypoint> w;
  for (int i = 0; i <= 60; ++i) w.push_back({Vec3(0.1 * i, 0.5 * std::sin(0.2 * i), 1.0 + 0.1 * std::cos(0.3 * i)), Quat::Identity()});
  GlobalPath path(w);
  PathDistanceGrid grid;
  grid.build(path, 5, 40, Vec3(2, 0, 1), 1.8, 0.3);
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(-2.2, 2.2);  // some positions outside the grid box
  RolloutBatch r;
  r.resize(2000, 10);
  for (std::size_t i = 0; i < 2000; ++i)
    for (std::size_t k = 0; k < 10; ++k) r.set_pose(i, k, {Vec3(2 + u(g), u(g) * 0.5, 1 + u(g) * 0.3), Quat::Identity()});
  for (std::size_t i = 0; i < 2000; ++i) ASSERT_EQ(cost_path(r, i, grid), cost_path(r, i, path, 5, 40)) << i;
}

TEST(CostTerms, PathSegmentBlocksGiveTheSameCostBitForBit) {
  // The same curved dense path; rollouts near it (where the running minimum skips most blocks)
  // and far from it (where every block is measured); windows whose length is not a multiple of
  // the block size, and a one-segment window.
  std::vector<Waypoint> w;
  for (int i = 0; i <= 60; ++i) w.push_back({Vec3(0.1 * i, 0.5 * std::sin(0.2 * i), 1.0 + 0.1 * std::cos(0.3 * i)), Quat::Identity()});
  GlobalPath path(w);
  std::mt19937_64 g(4);
  std::uniform_real_distribution<double> u(-1, 1);
  RolloutBatch r;
  r.resize(3000, 10);
  for (std::size_t i = 0; i < 3000; ++i) {
    const double spread = i % 3 == 0 ? 0.05 : (i % 3 == 1 ? 0.5 : 4.0);
    const Vec3 c(3 + 2.5 * u(g), 0.4 * u(g), 1.0);
    for (std::size_t k = 0; k < 10; ++k) r.set_pose(i, k, {c + spread * Vec3(u(g), u(g), u(g)) + Vec3(0.05 * k, 0, 0), Quat::Identity()});
  }
  for (auto [first, last] : {std::pair<std::size_t, std::size_t>{5, 40}, {0, 60}, {17, 18}, {3, 10}}) {
    PathSegmentBlocks blocks;
    blocks.build(path, first, last);
    ASSERT_FALSE(blocks.empty());
    for (std::size_t i = 0; i < 3000; ++i)
      ASSERT_EQ(blocks.cost(r, i), cost_path(r, i, path, first, last)) << first << "-" << last << " rollout " << i;
  }
  // The context picks the grid first, then the blocks, then the loop: all the same value.
  PathSegmentBlocks blocks;
  blocks.build(path, 5, 40);
  CostContext ctx;
  ctx.path = &path;
  ctx.path_segment_first = 5;
  ctx.path_segment_last = 40;
  ctx.path_blocks = &blocks;
  for (std::size_t i = 0; i < 3000; i += 7) EXPECT_EQ(cost_path(ctx, r, i), cost_path(r, i, path, 5, 40));
}

// Issue 16 (PlannerConfig::unknown_linear_scan): over the coordinate arrays, C_clear is the sum
// in point order in 4 interleaved partial sums (point k into lane k mod 4, then
// (s0 + s1) + (s2 + s3)), bit for bit; it agrees with the KD-tree's sum to rounding; C_face uses
// the lowest-index nearest point (a duplicated nearest point picks the first copy); the fused
// pass equals the separate forms; and a set of at most 256 points, or arrays that do not match
// the set, ignore the arrays.
TEST(CostTerms, UnknownArraysScanSumsInFourLanesInPointOrder) {
  std::mt19937_64 g(16);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t n : {257u, 1000u, 1003u, 5001u}) {
    std::vector<Vec3> pts;
    for (std::size_t k = 0; k < n; ++k) pts.push_back(Vec3(1.5, 0.2, 0.1) + 0.8 * Vec3(u(g), u(g), u(g)));
    pts[n / 2] = pts[n / 3];  // a duplicate
    const KdTreeMap map(pts);
    UnknownPointArrays arrays;
    arrays.assign(pts);
    CostContext ctx;
    ctx.unknown = &map;
    ctx.field_radius_m = 1.5;
    ctx.camera_axis_B = Vec3::UnitX();
    CostContext tree = ctx;
    ctx.unknown_arrays = &arrays;
    for (int trial = 0; trial < 200; ++trial) {
      const Vec3 p = trial == 0 ? pts[n / 3] : Vec3(u(g), u(g), u(g));
      const Quat q(Eigen::AngleAxisd(u(g) * 3, Vec3(u(g), u(g), 1).normalized()));
      double lane[4] = {0, 0, 0, 0};
      double best = INFINITY;
      std::size_t bi = 0;
      for (std::size_t k = 0; k < n; ++k) {
        const double d2 = squared_distance(p, pts[k]);
        if (d2 < 1.5 * 1.5) lane[k % 4] += 1.0 / std::max(d2, 0.05 * 0.05);
        if (d2 < best) best = d2, bi = k;
      }
      const double expected = (lane[0] + lane[1]) + (lane[2] + lane[3]);
      ASSERT_EQ(cost_clear(p, ctx), expected) << n << " " << trial;
      EXPECT_NEAR(cost_clear(p, ctx), cost_clear(p, &map, 1.5, 0.05), 1e-12 * expected);
      EXPECT_EQ(cost_clear(p, tree), cost_clear(p, &map, 1.5, 0.05));  // without arrays: the tree
      const double face = best > 1e-18 ? 1.0 - (q * Vec3::UnitX()).dot((pts[bi] - p) / std::sqrt(best)) : 0.0;
      ASSERT_EQ(cost_face(p, q, ctx), face) << n << " " << trial;
      double cl, fa;
      cost_clear_face(p, q, ctx, &cl, &fa);
      EXPECT_EQ(cl, cost_clear(p, ctx));
      EXPECT_EQ(fa, cost_face(p, q, ctx));
    }
  }
  // At most 256 points, or arrays of another size: the arrays are not read.
  std::vector<Vec3> small(256, Vec3(1, 0, 0));
  const KdTreeMap m(small);
  UnknownPointArrays wrong;
  wrong.assign(std::vector<Vec3>(300, Vec3(0.1, 0, 0)));
  CostContext c;
  c.unknown = &m;
  c.unknown_arrays = &wrong;
  EXPECT_EQ(cost_clear(Vec3::Zero(), c), 256.0);
}
}  // namespace OMNIDWA_UNITY_ID
