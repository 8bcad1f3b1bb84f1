#include <gtest/gtest.h>

#include <cmath>

#include "omnidwa/autonomy_stack.hpp"
#include "omnidwa/facing_rule.hpp"
#include "omnidwa_test_support.hpp"
#include "omnidwa_test_vehicle.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

GlobalPath straight(double x0, double x1) { return test::straight_path(x0, x1); }

// A 3 x 5 x 5 block of points 0.05 m apart in x, 0.1 m in y and z, its front face at x_front.
std::vector<Vec3> block_behind(double x_front) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 3; ++i)
    for (int j = -2; j <= 2; ++j)
      for (int k = -2; k <= 2; ++k) pts.push_back(Vec3(x_front - 0.05 * i, 0.1 * j, 1.5 + 0.1 * k));
  return pts;
}

void expect_same(const PlanResult& a, const PlanResult& b) {
  ASSERT_EQ(a.status, b.status);
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.best_index, b.best_index);
  const auto xa = a.command.to_array(), xb = b.command.to_array();
  for (int d = 0; d < 6; ++d) EXPECT_EQ(xa[d], xb[d]) << d;
  EXPECT_EQ(a.best_total, b.best_total);
  for (int t = 0; t < kCostTermCount; ++t) EXPECT_EQ(a.best_costs[t], b.best_costs[t]) << t;
  EXPECT_EQ(a.counts.rejected_unknown, b.counts.rejected_unknown);
  EXPECT_EQ(a.counts.pruned, b.counts.pruned);
}

}  // namespace

TEST(FacingRule, RelevantPoints) {
  const Vec3 p(0, 0, 0), d(1, 0, 0);
  EXPECT_TRUE(is_relevant(Vec3(1, 5, 0), p, d, 0.5));     // ahead (beside counts when ahead)
  EXPECT_FALSE(is_relevant(Vec3(-1, 0, 0), p, d, 0.5));   // behind, beyond the braking reach
  EXPECT_TRUE(is_relevant(Vec3(-0.4, 0, 0), p, d, 0.5));  // behind, within it
  EXPECT_FALSE(is_relevant(Vec3(0, 1, 0), p, d, 0.5));    // abeam (not ahead), beyond it
  EXPECT_TRUE(is_relevant(Vec3(0.3, 0, 0), p, Vec3::Zero(), 0.5));  // no direction: reach only
  EXPECT_FALSE(is_relevant(Vec3(3, 0, 0), p, Vec3::Zero(), 0.5));
  // A 45 deg cone: (1, 5, 0) is ahead of the half-space but 79 deg off the axis.
  const double c45 = std::cos(kPi / 4);
  EXPECT_FALSE(is_relevant(Vec3(1, 5, 0), RelevanceTest{p, d, 0.5, c45}));
  EXPECT_TRUE(is_relevant(Vec3(2, 1, 0), RelevanceTest{p, d, 0.5, c45}));   // 27 deg
  EXPECT_FALSE(is_relevant(Vec3(1, 1.01, 0), RelevanceTest{p, d, 0.5, c45}));  // just outside 45 deg
  // The braking test along the motion: within reach but beside the motion (moving +x) is not
  // relevant; within reach along it is; with no motion every direction counts.
  const RelevanceTest moving{p, Vec3::Zero(), 0.5, c45, Vec3(1, 0, 0)};
  EXPECT_FALSE(is_relevant(Vec3(0, 0.4, 0), moving));
  EXPECT_TRUE(is_relevant(Vec3(0.4, 0.1, 0), moving));
  EXPECT_TRUE(is_relevant(Vec3(0, 0.4, 0), RelevanceTest{p, Vec3::Zero(), 0.5, c45, Vec3::Zero()}));
  EXPECT_FALSE(is_relevant(Vec3(0.6, 0, 0), moving));  // beyond the reach
  Limits l;
  l.acceleration_max = {2.0, 1.0, 4.0, 1, 1, 1};
  EXPECT_DOUBLE_EQ(braking_reach_m(Vec3(2, 0, 0), l, 0.5), 4.0 / 2.0 + 0.5);  // a = min = 1
  FacingParams fp;
  fp.braking_margin_m = -1;
  ASSERT_EQ(fp.validate().size(), 1u);
  EXPECT_NE(fp.validate()[0].find("facing.braking_margin_m"), std::string::npos);
}

TEST(FacingRule, RelevantObstaclesRebuildOnlyWhenTheSubsetChanges) {
  KdTreeMap all({Vec3(1, 0, 0), Vec3(-2, 0, 0), Vec3(2, 1, 0)});
  RelevantObstacles r;
  const DistanceQuery* q = r.update(all, RelevanceTest{Vec3::Zero(), Vec3(1, 0, 0), 0.5});
  ASSERT_NE(q, nullptr);
  EXPECT_EQ(q->size(), 2u);
  EXPECT_EQ(q->points()[0], Vec3(1, 0, 0));
  EXPECT_EQ(q->points()[1], Vec3(2, 1, 0));
  EXPECT_EQ(r.update(all, RelevanceTest{Vec3(0.1, 0, 0), Vec3(1, 0, 0), 0.5}), q);  // same subset: no rebuild
  EXPECT_EQ(r.rebuilds(), 1u);
  EXPECT_EQ(r.update(all, RelevanceTest{Vec3::Zero(), Vec3(1, 0, 0), 3.0}), nullptr);  // all relevant: use `all`
  EXPECT_EQ(r.update(all, RelevanceTest{Vec3(5, 0, 0), Vec3(1, 0, 0), 0.1})->size(), 0u);  // none relevant
}

// An obstacle just behind the hovering vehicle: with the paper's rule Agile weights face it and
// keep clear of it; with Relevant it is neither ahead nor within the braking reach: Standard
// mode, C_face = C_clear = 0 for it, and eq. 1 still rejects the rollouts backwards into it.
TEST(FacingRule, ObstacleBehindIsIgnoredByTheCostsButNotByEquationOne) {
  auto make = [](FacingRule rule) {
    AutonomyStackConfig cfg;
    cfg.vehicle = test::omnicopter();
    cfg.planner.sampler.samples = 400;
    cfg.planner.prune_by_cost_bound = false;  // every rollout's validity is decided (counted)
    cfg.unknown_obstacles = true;
    cfg.unknown.confirm_frames = 1;  // the one frame below puts the block in O_u
    cfg.facing.rule = rule;
    auto s = std::make_unique<AutonomyStack>(cfg, std::vector<Vec3>{Vec3(50, 50, 0)}, LocalMapParams{}, 7);
    EXPECT_TRUE(s->problems().empty());
    s->set_path(straight(0, 10));
    // Rear of the vehicle at x = -0.575 (inflated); the block's face at -0.65 (0.65 m from the
    // body origin > the 0.5 m braking reach at hover).
    s->on_depth_frame(0.0, block_behind(-0.65), Vec3(-2.0, 0, 1.5));
    return s;
  };
  VehicleState st;
  st.T_W_B.p_W = Vec3(0, 0, 1.5);
  auto paper = make(FacingRule::Paper), relevant = make(FacingRule::Relevant);
  ASSERT_GT(paper->unknown_obstacles().size(), 0u);
  const PlanResult a = paper->plan(0.1, st).out.plan;
  const PlanResult b = relevant->plan(0.1, st).out.plan;
  EXPECT_EQ(paper->unknown_costs(), nullptr);
  ASSERT_NE(relevant->unknown_costs(), nullptr);
  EXPECT_EQ(relevant->unknown_costs()->size(), 0u);
  EXPECT_EQ(a.mode, PlannerMode::Agile);
  EXPECT_GT(a.best_costs[cost_term_index(CostTermId::Face)], 0.0);
  EXPECT_GT(a.best_costs[cost_term_index(CostTermId::Clear)], 0.0);
  EXPECT_EQ(b.mode, PlannerMode::Standard);
  EXPECT_EQ(b.best_costs[cost_term_index(CostTermId::Face)], 0.0);
  EXPECT_EQ(b.best_costs[cost_term_index(CostTermId::Clear)], 0.0);
  ASSERT_EQ(b.status, PlanStatus::Ok);
  EXPECT_GT(b.counts.rejected_unknown, 0u);  // backwards into the block: eq. 1
  const CollisionChecker checker(test::omnicopter());
  for (const Pose& P : b.best_rollout) EXPECT_FALSE(checker.pose_collides(P, paper->unknown_obstacles().query()));

  // Paper: the same decisions as a planner given O_u alone (today's Obstacles), bit for bit.
  PlannerConfig pc;
  pc.sampler.samples = 400;
  pc.prune_by_cost_bound = false;
  Planner direct(test::omnicopter(), pc);
  LocalMap map(std::vector<Vec3>{Vec3(50, 50, 0)}, LocalMapParams{});
  map.update(st.T_W_B.p_W);
  Rng rng(7);
  GlobalPath path = straight(0, 10);
  expect_same(direct.plan(st, path, {&map.local(), &paper->unknown_obstacles().query()}, rng), a);
}

// unknown_costs null is `unknown`; an equal set gives the same decision; a subset is exact under
// pruning (the best-first bounds are built from the set the costs use).
TEST(FacingRule, CostSetIsExactUnderPruning) {
  const VehicleModel v = test::omnicopter();
  PlannerConfig fast;
  fast.sampler.samples = 400;
  PlannerConfig plain = fast;
  plain.prune_by_cost_bound = false;
  std::vector<Vec3> all, ahead;
  for (int i = 0; i < 30; ++i) {
    const Vec3 o(1.6 + 0.03 * (i % 5), 0.5 + 0.04 * (i / 5), 1.5 + 0.02 * (i % 3));
    all.push_back(o);
    ahead.push_back(o);
  }
  for (const Vec3& o : block_behind(-0.8)) all.push_back(o);
  KdTreeMap all_q(all), same_q(all), ahead_q(ahead), stat(std::vector<Vec3>{Vec3(50, 50, 0)});
  VehicleState s;
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  s.twist_B.v_B = Vec3(0.4, 0, 0);
  const GlobalPath path = straight(0, 10);
  for (int seed = 0; seed < 5; ++seed) {
    Planner p1(v, fast), p2(v, fast), p3(v, fast), p4(v, plain);
    Rng r1(seed), r2(seed), r3(seed), r4(seed);
    const PlanResult a = p1.plan(s, path, {&stat, &all_q}, r1);
    const PlanResult b = p2.plan(s, path, {&stat, &all_q, &same_q}, r2);
    expect_same(a, b);
    Obstacles sub{&stat, &all_q, &ahead_q};
    const PlanResult c = p3.plan(s, path, sub, r3);
    const PlanResult d = p4.plan(s, path, sub, r4);
    ASSERT_EQ(c.status, PlanStatus::Ok);
    EXPECT_EQ(c.mode, PlannerMode::Agile);
    EXPECT_EQ(c.best_index, d.best_index) << seed;
    EXPECT_EQ(c.best_total, d.best_total) << seed;
    EXPECT_EQ(c.command.v_B, d.command.v_B) << seed;
  }
}
}  // namespace OMNIDWA_UNITY_ID
