#include <gtest/gtest.h>

#include <cstdlib>

#include "omnidwa/collision.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa_test_support.hpp"
#include "omnidwa_test_vehicle.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

// A curved, dense-waypoint path (like RRT* output): waypoints every 0.1 m along an S-curve
// in the xy-plane at z = 1.5, with the orientation following the tangent (yaw) and a slow
// roll oscillation, so the path asks for orientation changes.
GlobalPath s_curve(double length = 8.0, double step = 0.1) {
  std::vector<Waypoint> w;
  const int n = static_cast<int>(length / step);
  for (int i = 0; i <= n; ++i) {
    const double x = i * step;
    const double y = 1.0 * std::sin(x * 2 * M_PI / 8.0);
    const double dy = 1.0 * 2 * M_PI / 8.0 * std::cos(x * 2 * M_PI / 8.0);
    const double yaw = std::atan2(dy, 1.0);
    const double roll = 0.3 * std::sin(x * 2 * M_PI / 4.0);
    const Quat q = Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())) * Quat(Eigen::AngleAxisd(roll, Vec3::UnitX()));
    w.push_back({Vec3(x, y, 1.5), q});
  }
  return GlobalPath(w);
}

int property_cases() {
  if (const char* s = std::getenv("OMNIDWA_PROPERTY_CASES")) return std::max(1, std::atoi(s));
  return 10000;
}

}  // namespace

TEST(Planner, InvalidInputNeverCrashes) {
  Planner planner(test::omnicopter(), PlannerConfig{});
  ASSERT_TRUE(planner.problems().empty());
  const GlobalPath path = s_curve();
  Rng rng(1);
  VehicleState s;
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  auto bad = s;
  bad.T_W_B.p_W.x() = std::nan("");
  EXPECT_EQ(planner.plan(bad, path, {}, rng).status, PlanStatus::InvalidInput);
  bad = s;
  bad.twist_B.omega_B.z() = INFINITY;
  EXPECT_EQ(planner.plan(bad, path, {}, rng).status, PlanStatus::InvalidInput);
  bad = s;
  bad.T_W_B.q_W_B = Quat(1.5, 0, 0, 0);
  const auto r = planner.plan(bad, path, {}, rng);
  EXPECT_EQ(r.status, PlanStatus::InvalidInput);
  EXPECT_NE(r.message.find("quaternion"), std::string::npos);
  EXPECT_EQ(planner.plan(s, GlobalPath{}, {}, rng).status, PlanStatus::InvalidInput);
  // Inconsistent limits: the planner reports them and refuses to plan.
  VehicleModel v = test::omnicopter();
  v.limits.velocity_max[2] = -1.0;
  Planner broken(v, PlannerConfig{});
  EXPECT_FALSE(broken.problems().empty());
  const auto rb = broken.plan(s, path, {}, rng);
  EXPECT_EQ(rb.status, PlanStatus::InvalidInput);
  EXPECT_NE(rb.message.find("velocity_max.vz"), std::string::npos);
  PlannerConfig c;
  c.sampler.exploration_ratio = 0.9;
  EXPECT_FALSE(Planner(test::omnicopter(), c).problems().empty());
}

TEST(Planner, NoFeasibleTrajectoryBrakes) {
  PlannerConfig c;
  c.sampler.samples = 200;
  c.emergency_brake = EmergencyBrake::Window;  // the paper's dynamic-window brake (Stop: test_safety_fallbacks)
  Planner planner(test::omnicopter(), c);
  // Vehicle already inside an obstacle cloud: every rollout collides.
  std::vector<Vec3> pts;
  for (int i = -5; i <= 5; ++i)
    for (int j = -5; j <= 5; ++j) pts.emplace_back(0.1 * i, 0.1 * j, 1.5);
  KdTreeMap map(pts);
  VehicleState s;
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  s.twist_B.v_B = Vec3(0.5, 0, 0);
  Rng rng(2);
  const auto r = planner.plan(s, s_curve(), {&map, nullptr}, rng);
  EXPECT_EQ(r.status, PlanStatus::NoFeasibleTrajectory);
  EXPECT_EQ(r.counts.feasible, 0u);
  EXPECT_EQ(r.counts.rejected_static, r.counts.sampled);
  // Braking: vx window [0.3, 0.7] -> 0.3, every other axis 0.
  EXPECT_DOUBLE_EQ(r.command.v_B.x(), 0.3);
  EXPECT_EQ(r.command.v_B.y(), 0.0);
  EXPECT_EQ(r.command.omega_B.norm(), 0.0);
}

TEST(Planner, SameInputsAndSeedGiveTheSameCommandBitForBit) {
  const GlobalPath path = s_curve();
  std::vector<Vec3> pts;
  std::mt19937_64 g(5);
  for (int i = 0; i < 300; ++i) pts.push_back(test::random_vec(g, -2, 8));
  KdTreeMap map(pts);
  BruteForceMap unknown({Vec3(1.5, 0.8, 1.5), Vec3(1.6, 0.8, 1.5)});
  VehicleState s;
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  s.twist_B.v_B = Vec3(0.3, 0.1, 0);
  for (int threads : {1, 2}) {
    PlannerConfig c;
    c.threads = threads;
    Planner a(test::omnicopter(), c), b(test::omnicopter(), PlannerConfig{});
    Rng r1(77), r2(77);
    for (int cycle = 0; cycle < 3; ++cycle) {
      const auto ra = a.plan(s, path, {&map, &unknown}, r1);
      const auto rb = b.plan(s, path, {&map, &unknown}, r2);
      ASSERT_EQ(ra.status, rb.status);
      EXPECT_EQ(ra.mode, PlannerMode::Agile);
      const auto xa = ra.command.to_array(), xb = rb.command.to_array();
      for (int d = 0; d < 6; ++d) EXPECT_EQ(xa[d], xb[d]);  // bit-identical
      EXPECT_EQ(ra.best_total, rb.best_total);
      EXPECT_EQ(ra.counts.feasible, rb.counts.feasible);
    }
  }
}

// Best-first pass 2 in parallel batches: a dense cloud around the vehicle makes many of the
// samples with the smallest lower bound collide, so pass 2 runs batches of 32 and more, which
// are split over the threads. Command, J and every count are the same for 1 and 2 threads.
TEST(Planner, BestFirstParallelBatchesDoNotDependOnTheThreadCount) {
  const GlobalPath path = s_curve();
  std::vector<Vec3> pts;
  std::mt19937_64 g(9);
  while (pts.size() < 4000) {
    const Vec3 p = test::random_vec(g, -3, 3) + Vec3(0, 0, 1.5);
    if (p.norm() > 0.0 && (p - Vec3(0, 0, 1.5)).norm() > 0.75) pts.push_back(p);
  }
  KdTreeMap map(pts);
  VehicleState s;
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  s.twist_B.v_B = Vec3(0.4, 0.0, 0);
  PlannerConfig c1;
  c1.sampler.samples = 5000;
  PlannerConfig c2 = c1;
  c2.threads = 2;
  Planner a(test::omnicopter(), c1), b(test::omnicopter(), c2);
  Rng r1(3), r2(3);
  std::size_t full = 0;
  for (int cycle = 0; cycle < 3; ++cycle) {
    const auto ra = a.plan(s, path, {&map, nullptr}, r1);
    const auto rb = b.plan(s, path, {&map, nullptr}, r2);
    ASSERT_EQ(ra.status, rb.status);
    const auto xa = ra.command.to_array(), xb = rb.command.to_array();
    for (int d = 0; d < 6; ++d) EXPECT_EQ(xa[d], xb[d]);  // bit-identical
    EXPECT_EQ(ra.best_total, rb.best_total);
    EXPECT_EQ(ra.best_index, rb.best_index);
    EXPECT_EQ(ra.counts.feasible, rb.counts.feasible);
    EXPECT_EQ(ra.counts.pruned, rb.counts.pruned);
    EXPECT_EQ(ra.counts.rejected_static, rb.counts.rejected_static);
    EXPECT_EQ(ra.counts.evaluated, ra.counts.sampled);
    // Samples evaluated in full in pass 2 (the 2 seeds aside): feasible ones not pruned there,
    // plus the rejected ones.
    full += ra.counts.rejected_static + ra.counts.feasible;
  }
  // Batches of 8 + 16 + 32 = 56 samples before the first parallel batch: more than that many
  // full evaluations in some cycle means a parallel batch ran.
  EXPECT_GT(full, 3u * 56u) << full;
}

// >= 10,000 seeded random worlds and states (OMNIDWA_PROPERTY_CASES overrides the count):
// a command returned with status Ok never violates eq. 1 (brute-force oracle over static and
// unknown points) and always lies inside the dynamic window.
TEST(Planner, PropertyOkCommandsAreCollisionFreeAndInsideTheWindow) {
  const VehicleModel v = test::omnicopter();
  PlannerConfig c;
  c.sampler.samples = 40;
  c.poses_per_rollout = 6;
  Planner planner(v, c);
  const GlobalPath path = s_curve();
  std::mt19937_64 g(123);
  std::uniform_real_distribution<double> u(0, 1);
  const int cases = property_cases();
  int ok = 0, none = 0;
  for (int n = 0; n < cases; ++n) {
    std::vector<Vec3> stat, unk;
    const int ns = static_cast<int>(u(g) * 60), nu = static_cast<int>(u(g) * 10);
    VehicleState s;
    s.T_W_B = {test::random_vec(g, 0, 6), test::random_quat(g)};
    s.T_W_B.p_W.z() = 1.5;
    for (int d = 0; d < 6; ++d) {
      const double vm = v.limits.velocity_max[d];
      (d < 3 ? s.twist_B.v_B : s.twist_B.omega_B)[d % 3] = (u(g) * 2.4 - 1.2) * vm;  // sometimes beyond limits
    }
    for (int i = 0; i < ns; ++i) stat.push_back(s.T_W_B.p_W + test::random_vec(g, -2, 2));
    for (int i = 0; i < nu; ++i) unk.push_back(s.T_W_B.p_W + test::random_vec(g, -2, 2));
    KdTreeMap smap(stat), umap(unk);
    Rng rng(n);
    planner.reset();
    const auto r = planner.plan(s, path, {&smap, &umap}, rng);
    ASSERT_NE(r.status, PlanStatus::InvalidInput) << r.message;
    if (r.status == PlanStatus::NoFeasibleTrajectory)  // the emergency brake (default: the zero twist)
      EXPECT_EQ(r.command.to_array(), emergency_brake_command(c, r.window).to_array()) << "case " << n;
    else
      EXPECT_TRUE(r.window.contains(r.command)) << "case " << n;
    if (r.status != PlanStatus::Ok) {
      ++none;
      continue;
    }
    ++ok;
    TwistBatch tb;
    tb.resize(1);
    tb.set(0, r.command);
    RolloutBatch rb;
    rb.resize(1, c.poses_per_rollout);
    compute_rollouts(s.T_W_B.q_W_B.norm() == 1.0 ? s.T_W_B : Pose{s.T_W_B.p_W, s.T_W_B.q_W_B.normalized()}, tb,
                     c.horizon_s, rb, 0, 1);
    std::vector<Vec3> all = stat;
    all.insert(all.end(), unk.begin(), unk.end());
    // eq. 1 with the cycle's inflation (margin recovery lowers it inside the margin).
    VehicleModel v_eff = v;
    v_eff.inflation_m = r.effective_inflation_m;
    ASSERT_EQ(first_collision_brute_force(v_eff, rb, 0, all), -1) << "case " << n;
    if (!r.margin_recovery) ASSERT_EQ(first_collision_brute_force(v, rb, 0, all), -1) << "case " << n;
  }
  // Both outcomes occur, so the property is exercised.
  EXPECT_GT(ok, cases / 4);
  EXPECT_GT(none, 0);
}

// Open loop: apply the command exactly for one period, repeat, along a curved dense-waypoint
// path: mean cross-track < 0.1 m and mean heading error < 13 deg (the paper's figures).
TEST(Planner, OpenLoopKinematicPathFollowing) {
  PlannerConfig c;  // paper baseline weights, adaptive sampling
  Planner planner(test::omnicopter(), c);
  const GlobalPath path = s_curve();
  VehicleState s;
  s.T_W_B = {path.waypoints()[0].p_W, path.waypoints()[0].q_W_B};
  Rng rng(42);
  double sum_ct = 0, sum_head = 0;
  int n = 0;
  bool reached = false;
  for (int cycle = 0; cycle < 400 && !reached; ++cycle) {
    const auto r = planner.plan(s, path, {}, rng);
    ASSERT_NE(r.status, PlanStatus::InvalidInput);
    if (r.status == PlanStatus::GoalReached) {
      reached = true;
      break;
    }
    ASSERT_EQ(r.status, PlanStatus::Ok);
    sum_ct += planner.tracker().cross_track_m();
    sum_head += rotation_angle(s.T_W_B.q_W_B, planner.tracker().reference().q_W_B);
    ++n;
    s.T_W_B = integrate_twist(s.T_W_B, r.command, c.period_s);
    s.twist_B = r.command;
  }
  ASSERT_TRUE(reached);
  const double mean_ct = sum_ct / n, mean_head_deg = sum_head / n * 180 / M_PI;
  RecordProperty("mean_cross_track_m", std::to_string(mean_ct));
  RecordProperty("mean_heading_deg", std::to_string(mean_head_deg));
  EXPECT_LT(mean_ct, 0.1);
  EXPECT_LT(mean_head_deg, 13.0);
}

TEST(Planner, AnytimeDeadlineReturnsTheBestSoFar) {
  PlannerConfig c;
  c.sampler.samples = 5000;
  c.deadline_s = 1e-9;  // expires at once
  VehicleState s;
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  // Best-first (default): slots 0 and 1 in full, pass 1 bounds the first chunk (256 commands)
  // and prunes those already above the seed bound, pass 2 decides its first batch (the 8
  // survivors with the smallest lower bound of J) and stops: the rest of the chunk is undecided.
  {
    Planner planner(test::omnicopter(), c);
    Rng rng(3);
    const auto r = planner.plan(s, s_curve(), {}, rng);
    EXPECT_EQ(r.status, PlanStatus::Ok);
    EXPECT_TRUE(r.deadline_hit);
    EXPECT_EQ(r.counts.sampled, 5002u);
    EXPECT_GE(r.counts.evaluated, 2u + 8u);
    EXPECT_LE(r.counts.evaluated, 256u);  // chunk 0 at most (the later chunks were not bounded)
    // No obstacles: every decided command is valid or pruned by the cost bound.
    EXPECT_EQ(r.counts.feasible + r.counts.pruned, r.counts.evaluated);
    EXPECT_GT(r.counts.feasible, 2u);  // the two slots and at least one of the batch
    EXPECT_LT(r.best_index, 256);
  }
  // One-pass chunked pruning: only the first chunk (256 commands) is evaluated.
  PlannerConfig chunked = c;
  chunked.best_first = false;
  Planner planner(test::omnicopter(), chunked);
  Rng rng(3);
  const auto r = planner.plan(s, s_curve(), {}, rng);
  EXPECT_EQ(r.status, PlanStatus::Ok);
  EXPECT_TRUE(r.deadline_hit);
  EXPECT_EQ(r.counts.sampled, 5002u);
  EXPECT_EQ(r.counts.evaluated, 256u);
  EXPECT_EQ(r.counts.feasible + r.counts.pruned, 256u);
  EXPECT_GT(r.counts.feasible, 0u);
  EXPECT_LT(r.best_index, 256);
  // Without a deadline every command is evaluated.
  PlannerConfig free_cfg = c;
  free_cfg.deadline_s = 0;
  Planner p2(test::omnicopter(), free_cfg);
  Rng rng2(3);
  const auto r2 = p2.plan(s, s_curve(), {}, rng2);
  EXPECT_FALSE(r2.deadline_hit);
  EXPECT_EQ(r2.counts.evaluated, 5002u);
}
}  // namespace OMNIDWA_UNITY_ID
