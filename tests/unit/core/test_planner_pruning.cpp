// The fast evaluation paths (branch and bound over the cost, the whole-rollout collision
// bound, per-sample random streams, the distance-field backend) must not change a single
// decision: the same command, index, J and per-term costs as the paper-faithful evaluation.
#include <gtest/gtest.h>

#include <cstdlib>

#include "omnidwa/collision.hpp"
#include "omnidwa_test_planner.hpp"
#include "omnidwa/distance_field.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa_test_support.hpp"
#include "omnidwa_test_vehicle.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

GlobalPath wavy_path() {
  std::vector<Waypoint> w;
  for (int i = 0; i <= 80; ++i) {
    const double x = 0.1 * i;
    const double yaw = 0.4 * std::sin(0.5 * x);
    w.push_back({Vec3(x, 0.8 * std::sin(0.6 * x), 1.5 + 0.2 * std::sin(0.3 * x)), Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()))});
  }
  return GlobalPath(w);
}

int cases(int fallback) {
  if (const char* s = std::getenv("OMNIDWA_PROPERTY_CASES")) return std::max(1, std::atoi(s) / 30);
  return fallback;
}

using test::expect_same_decision;

}  // namespace

// Random worlds (static clutter near the path, a small O_u cluster in half of them, so both
// Standard and Agile weights are exercised), three consecutive cycles each so the previous
// best and the seed bound evolve: the fast configuration (defaults: pruning, both early-outs,
// path grid, distance-field map) decides exactly as the faithful one (KD-tree, per-sphere,
// plain C_path, no pruning) and as the plain evaluation with everything else fast.
TEST(PlannerPruning, FastPathsDecideExactlyAsTheFaithfulEvaluation) {
  const VehicleModel v = test::omnicopter();
  const GlobalPath path = wavy_path();
  std::mt19937_64 g(2024);
  std::uniform_real_distribution<double> u(0, 1);
  PlannerConfig fast;
  fast.sampler.samples = 400;
  PlannerConfig plain = fast;
  plain.prune_by_cost_bound = false;
  PlannerConfig chunked = fast;  // one-pass pruning instead of best-first
  chunked.best_first = false;
  const PlannerConfig faithful = fast.paper_faithful();
  // paper_faithful(): per-sphere test only, the plain segment loop, no pruning.
  EXPECT_FALSE(faithful.prune_by_cost_bound || faithful.collision.bounding_sphere_early_out ||
               faithful.collision.rollout_bound_early_out || faithful.path_grid_cell_m != 0.0);
  std::size_t pruned = 0, rejected = 0, ok = 0;
  const int n_cases = cases(120);
  for (int n = 0; n < n_cases; ++n) {
    VehicleState s;
    s.T_W_B = {Vec3(u(g) * 6, u(g) * 1.0 - 0.5, 1.3 + 0.4 * u(g)), Quat(Eigen::AngleAxisd(u(g) - 0.5, Vec3::UnitZ()))};
    s.twist_B = {Vec3(u(g) * 0.6, u(g) * 0.2 - 0.1, 0), Vec3(0, 0, u(g) * 0.4 - 0.2)};
    std::vector<Vec3> stat, unk;
    const int ns = static_cast<int>(u(g) * 400);
    for (int i = 0; i < ns; ++i) stat.push_back(s.T_W_B.p_W + Vec3(u(g) * 5 - 2.5, u(g) * 5 - 2.5, u(g) * 3 - 1.5));
    if (n % 2)
      for (int i = 0; i < 30; ++i) unk.push_back(s.T_W_B.p_W + Vec3(1.5, 0.6, 0) + 0.3 * Vec3(u(g), u(g), u(g)));
    KdTreeMap kd(stat);
    FieldBackedMap field(stat, s.T_W_B.p_W, DistanceFieldParams{0.05, 4.0});
    BruteForceMap unknown(unk);
    Planner pf(v, fast), pp(v, plain), pa(v, faithful), pc(v, chunked);
    Rng r1(n), r2(n), r3(n), r4(n);
    for (int cycle = 0; cycle < 3; ++cycle) {
      const auto a = pf.plan(s, path, {&field, &unknown}, r1);
      const auto b = pp.plan(s, path, {&kd, &unknown}, r2);
      const auto c = pa.plan(s, path, {&kd, &unknown}, r3);
      const auto d = pc.plan(s, path, {&field, &unknown}, r4);
      expect_same_decision(a, b, n);
      expect_same_decision(a, c, n);
      expect_same_decision(a, d, n);
      EXPECT_EQ(d.counts.evaluated, d.counts.feasible + d.counts.rejected_static + d.counts.rejected_unknown + d.counts.rejected_tilt + d.counts.rejected_unobserved + d.counts.pruned);
      if (HasFatalFailure()) return;
      // The counts add up, and the plain runs never prune.
      EXPECT_EQ(a.counts.evaluated, a.counts.feasible + a.counts.rejected_static + a.counts.rejected_unknown + a.counts.rejected_tilt + a.counts.rejected_unobserved + a.counts.pruned);
      EXPECT_EQ(b.counts.pruned, 0u);
      EXPECT_EQ(b.counts.feasible, c.counts.feasible);  // same rollouts, same validity
      pruned += a.counts.pruned;
      rejected += b.counts.rejected_static + b.counts.rejected_unknown;
      ok += a.status == PlanStatus::Ok;
      s.T_W_B = a.status == PlanStatus::Ok ? a.best_rollout[1] : s.T_W_B;
      s.twist_B = a.command;
    }
  }
  // The cases are not trivial: most cycles found a command, many samples were rejected by
  // eq. 1, and pruning skipped part of the work (about a quarter of the samples here).
  EXPECT_GT(ok, static_cast<std::size_t>(n_cases));
  EXPECT_GT(rejected, static_cast<std::size_t>(n_cases) * 10);
  EXPECT_GT(pruned, static_cast<std::size_t>(n_cases) * 3 * 400 / 10);
}

// Per-sample streams: the same samples for any split of the index range (so for any thread
// count), inside the window, in the stages' proportions, and different for another seed.
TEST(PlannerPruning, SampleStreamsDoNotDependOnTheSplit) {
  Limits l;
  const DynamicWindow w = compute_dynamic_window(Twist{Vec3(0.5, 0, -0.2), Vec3(0.1, 0, 0.3)}, l, 0.2);
  SamplerConfig c;
  c.samples = 2000;
  std::vector<SampleStage> stages;
  assign_stages(c, stages);
  const Twist best{Vec3(0.6, 0.1, -0.1), Vec3(0, 0, 0.4)};
  TwistBatch whole, split, other;
  for (auto* b : {&whole, &split, &other}) b->resize(stages.size());
  sample_twists_streams(c, w, Twist{}, best, 42, stages, whole, 0, stages.size());
  sample_twists_streams(c, w, Twist{}, best, 42, stages, split, 700, stages.size());
  sample_twists_streams(c, w, Twist{}, best, 42, stages, split, 0, 700);
  sample_twists_streams(c, w, Twist{}, best, 43, stages, other, 0, stages.size());
  for (int d = 0; d < 6; ++d) EXPECT_EQ(whole.v[d], split.v[d]);
  EXPECT_NE(whole.v[0], other.v[0]);
  double mean_focused = 0;
  int focused = 0;
  for (std::size_t i = 0; i < stages.size(); ++i) {
    EXPECT_TRUE(w.contains(whole.get(i))) << i;
    if (stages[i] == SampleStage::Focused) mean_focused += whole.v[0][i], ++focused;
  }
  EXPECT_EQ(focused, 500);  // round(2000 * 0.25)
  // sigma = 0.1 * width 0.4 = 0.04 m/s around 0.6; 500 samples: standard error 0.0018.
  EXPECT_NEAR(mean_focused / focused, 0.6, 0.01);
  // Uniform exploration over vx in [0.3, 0.7]: mean 0.5 +- 0.01 (sd 0.115, 1000 samples).
  double mean_explore = 0;
  int explore = 0;
  for (std::size_t i = 0; i < stages.size(); ++i)
    if (stages[i] == SampleStage::Exploration) mean_explore += whole.v[0][i], ++explore;
  EXPECT_NEAR(mean_explore / explore, 0.5, 0.015);
}

// The whole-rollout bound never clears a rollout the oracle finds colliding.
TEST(PlannerPruning, RolloutBoundIsConservative) {
  const VehicleModel v = test::omnicopter();
  const CollisionChecker checker(v, {.bounding_sphere_early_out = false, .rollout_bound_early_out = true});
  // reach: every sphere lies within rho of the body origin.
  for (std::size_t i = 0; i < v.spheres.size(); ++i)
    EXPECT_LE(v.spheres[i].center_B.norm() + v.inflated_radius(i), checker.reach_radius() + 1e-15);
  std::mt19937_64 g(9);
  std::uniform_real_distribution<double> u(-1, 1);
  TwistBatch tw;
  RolloutBatch rb;
  const int n = 20000;
  tw.resize(n);
  rb.resize(n, 10);
  for (int i = 0; i < n; ++i) tw.set(i, Twist{Vec3(u(g), u(g), u(g)), Vec3(u(g), u(g), u(g)) * 2.0});
  const Pose T0{Vec3(0, 0, 1.5), Quat(Eigen::AngleAxisd(0.3, Vec3(1, 1, 0).normalized()))};
  compute_rollouts(T0, tw, 1.0, rb, 0, n);
  // Points on a shell 1.2-2.0 m from the start: rollouts reach up to sqrt(3) m + rho ~ 2.3 m.
  std::vector<Vec3> pts;
  while (pts.size() < 200) {
    const Vec3 d(u(g), u(g), u(g));
    if (d.norm() < 1e-3 || d.norm() > 1.0) continue;
    pts.push_back(T0.p_W + d.normalized() * (1.2 + 0.8 * (0.5 + 0.5 * u(g))));
  }
  KdTreeMap map(pts);
  const double d0 = std::sqrt(map.nearest_squared(T0.p_W));
  int cleared = 0, colliding = 0;
  for (int i = 0; i < n; ++i) {
    const double speed = tw.get(i).v_B.norm();
    const int oracle = first_collision_brute_force(v, rb, i, pts);
    colliding += oracle >= 0;
    if (checker.rollout_clear_by_bound(d0, speed, 1.0)) {
      ++cleared;
      EXPECT_EQ(oracle, -1) << i;
    }
  }
  // Both branches happen: the bound clears slow rollouts, fast ones reach the points.
  EXPECT_GT(cleared, 100);
  EXPECT_GT(colliding, 100);
  // Off: never clears.
  const CollisionChecker off(v);
  EXPECT_FALSE(off.rollout_clear_by_bound(1e9, 0.0, 1.0));
}

// The fused eqs. 7 and 8 equal the separate terms bit for bit.
TEST(PlannerPruning, FusedClearanceAndFacingEqualTheSeparateTerms) {
  std::mt19937_64 g(4);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3> pts;
  for (int i = 0; i < 80; ++i) pts.push_back(Vec3(u(g), u(g), u(g)) * 2.0);
  pts.push_back(pts[3]);  // a duplicate: the nearest keeps the lowest index
  BruteForceMap unknown(pts);
  CostContext ctx;
  ctx.unknown = &unknown;
  ctx.camera_axis_B = Vec3(1, 0.2, 0).normalized();
  for (int k = 0; k < 2000; ++k) {
    const Vec3 p = Vec3(u(g), u(g), u(g)) * 3.0;
    const Quat q = test::random_quat(g);
    double cl, fa;
    cost_clear_face(p, q, ctx, &cl, &fa);
    EXPECT_EQ(cl, cost_clear(p, &unknown, ctx.field_radius_m, ctx.clearance_min_distance_m));
    EXPECT_EQ(fa, cost_face(p, q, ctx.camera_axis_B, &unknown));
  }
}
}  // namespace OMNIDWA_UNITY_ID
