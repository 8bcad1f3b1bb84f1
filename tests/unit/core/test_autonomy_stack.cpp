#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "omnidwa/autonomy_stack.hpp"
#include "omnidwa_test_support.hpp"
#include "omnidwa_test_vehicle.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

GlobalPath straight(double x0, double x1) { return test::straight_path(x0, x1); }

AutonomyStackConfig small_config() {
  AutonomyStackConfig c;
  c.vehicle = test::omnicopter();
  c.planner.sampler.samples = 200;
  // The paper's mechanisms (the stack's issue-13 options have tests of their own).
  c.unknown = test::ttl_memory();
  c.evasion = test::paper_evasion();
  c.supervisor = test::paper_supervisor();
  // The odometry of these tests does not follow the commands (a held hover): the disturbance
  // compensation would read that as a push (its tests: test_disturbance_observer.cpp).
  c.prediction.disturbance.compensation = false;
  return c;
}

// A static map far away from the test flights (the planner needs a non-empty map).
std::vector<Vec3> far_wall() { return {Vec3(50, 50, 0), Vec3(50, 51, 0), Vec3(51, 50, 0)}; }

VehicleState hover_at(const Vec3& p) {
  VehicleState s;
  s.T_W_B.p_W = p;
  return s;
}

// A small block of points 2 m ahead of the vehicle (a 3x3x3 grid, 0.1 m apart).
std::vector<Vec3> block(const Vec3& c) {
  std::vector<Vec3> pts;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k) pts.push_back(c + 0.1 * Vec3(i, j, k));
  return pts;
}

}  // namespace

TEST(AutonomyStack, DepthFrameFillsTheUnknownMapAndSwitchesToAgile) {
  AutonomyStackConfig cfg = small_config();
  cfg.unknown_obstacles = true;
  AutonomyStack stack(cfg, far_wall(), LocalMapParams{}, 1);
  ASSERT_TRUE(stack.problems().empty());
  stack.set_path(straight(0, 10));
  const VehicleState s = hover_at(Vec3(0, 0, 1.5));

  // No frame yet: Standard weights, an empty O_u.
  const CycleRecord& c0 = stack.plan(0.0, s);
  ASSERT_TRUE(c0.out.planned);
  EXPECT_EQ(c0.out.mode, PlannerMode::Standard);
  EXPECT_EQ(c0.unknown_points, 0u);
  EXPECT_DOUBLE_EQ(c0.t, 0.0);

  // A frame with an obstacle 2 m ahead (camera at the vehicle's front): O_u > 0 -> Agile (eq. 9).
  stack.on_depth_frame(0.1, block(Vec3(2.0, 0, 1.5)), Vec3(0.25, 0, 1.5));
  EXPECT_GT(stack.unknown_obstacles().size(), 0u);
  const CycleRecord& c1 = stack.plan(0.2, s);
  ASSERT_TRUE(c1.out.planned);
  EXPECT_EQ(c1.out.mode, PlannerMode::Agile);
  EXPECT_EQ(c1.unknown_points, stack.unknown_obstacles().size());
  EXPECT_EQ(c1.threats, 0u);
  EXPECT_EQ(c1.out.command.v_B, c1.out.plan.command.v_B);
  EXPECT_FALSE(c1.cross_track_m.has_value());
  EXPECT_FALSE(c1.clearance_m.has_value());

  // The TTL (2 s) expires the voxels at the next plan step without frames: back to Standard.
  const CycleRecord& c2 = stack.plan(2.2, s);
  EXPECT_EQ(c2.unknown_points, 0u);
  EXPECT_EQ(c2.out.mode, PlannerMode::Standard);
}

TEST(AutonomyStack, FramesAreIgnoredWithoutUnknownObstacles) {
  AutonomyStack stack(small_config(), far_wall(), LocalMapParams{}, 1);
  stack.set_path(straight(0, 10));
  stack.on_depth_frame(0.0, block(Vec3(2.0, 0, 1.5)), Vec3(0.25, 0, 1.5));
  EXPECT_EQ(stack.unknown_obstacles().size(), 0u);
  EXPECT_EQ(stack.plan(0.0, hover_at(Vec3(0, 0, 1.5))).out.mode, PlannerMode::Standard);
}

TEST(AutonomyStack, ArtificialThreatPreemptsPathFollowingWithAnEvasion) {
  AutonomyStackConfig cfg = small_config();
  cfg.threat_source = ThreatSource::Artificial;
  AutonomyStack stack(cfg, far_wall(), LocalMapParams{}, 3);
  stack.set_path(straight(0, 10));
  // The supervisor test's threat: id 7 at (0.3, 2, 1.5) flying -y at 4 m/s toward the
  // hovering vehicle: t_cpa 0.5 s, d_miss 0.3 m: risk; e_opt = +z.
  ThreatMessage m;
  m.p_W = Vec3(0.3, 2.0, 1.5);
  m.v_W = Vec3(0, -4, 0);
  m.stamp_s = 0.0;
  m.radius_m = 0.1;
  m.id = 7;
  stack.on_threats({m});
  const CycleRecord& c = stack.plan(0.0, hover_at(Vec3(0, 0, 1.5)));
  EXPECT_EQ(c.threats, 1u);
  EXPECT_EQ(c.out.state, SupervisorState::Evade);
  ASSERT_TRUE(c.out.evasion_evaluated);
  EXPECT_EQ(c.out.evasion.status, EvasionPlan::Status::Evade);
  EXPECT_FALSE(c.out.planned);
  ASSERT_EQ(c.out.transitions_this_step.size(), 1u);
  const Transition& tr = c.out.transitions_this_step[0];
  EXPECT_EQ(tr.reason, TransitionReason::ThreatAtRisk);
  EXPECT_EQ(tr.threat_id, 7);
  EXPECT_EQ(tr.candidate, 0);
  EXPECT_NEAR((c.out.command.v_B - Vec3(0, 0, 0.2)).norm(), 0.0, 1e-12);
}

TEST(AutonomyStack, ThreatsAreIgnoredWithoutAThreatSource) {
  AutonomyStack stack(small_config(), far_wall(), LocalMapParams{}, 3);
  stack.set_path(straight(0, 10));
  ThreatMessage m;
  m.p_W = Vec3(0.3, 2.0, 1.5);
  m.v_W = Vec3(0, -4, 0);
  m.radius_m = 0.1;
  m.id = 7;
  stack.on_threats({m});
  const CycleRecord& c = stack.plan(0.0, hover_at(Vec3(0, 0, 1.5)));
  EXPECT_EQ(c.threats, 0u);
  EXPECT_EQ(c.out.state, SupervisorState::FollowPath);
  EXPECT_TRUE(c.out.planned);
}

TEST(AutonomyStack, SameCommandsAsTheSupervisorItWraps) {
  // The stack adds no decision: its commands equal a bare Supervisor's on the same inputs.
  AutonomyStackConfig cfg = small_config();
  AutonomyStack stack(cfg, far_wall(), LocalMapParams{}, 11);
  const GlobalPath path = straight(0, 10);
  stack.set_path(path);
  Supervisor sup(cfg.vehicle, cfg.planner, cfg.evasion, cfg.supervisor);
  LocalMap map(far_wall(), LocalMapParams{});
  Rng rng(11);
  VehicleState s = hover_at(Vec3(0, 0, 1.5));
  SupervisorOutput out;
  for (int k = 0; k < 5; ++k) {
    const double t = 0.2 * k;
    map.update(s.T_W_B.p_W);
    sup.step(t, s, path, {&map.local(), nullptr}, {}, rng, out);
    const CycleRecord& c = stack.plan(t, s);
    EXPECT_EQ(c.out.command.v_B, out.command.v_B) << k;
    EXPECT_EQ(c.out.command.omega_B, out.command.omega_B) << k;
    s.T_W_B = integrate_twist(s.T_W_B, out.command, 0.2);
    s.twist_B = out.command;
  }
}

TEST(AutonomyStack, InvalidOdometryBrakesToZeroAndInvalidFramesChangeNothing) {
  AutonomyStackConfig cfg = small_config();
  cfg.unknown_obstacles = true;
  AutonomyStack stack(cfg, far_wall(), LocalMapParams{}, 1);
  stack.set_path(straight(0, 10));
  const double nan = std::numeric_limits<double>::quiet_NaN();

  // A frame with a non-finite origin or stamp is rejected whole.
  stack.on_depth_frame(0.0, block(Vec3(2.0, 0, 1.5)), Vec3(nan, 0, 1.5));
  EXPECT_EQ(stack.unknown_obstacles().size(), 0u);
  stack.on_depth_frame(nan, block(Vec3(2.0, 0, 1.5)), Vec3(0.25, 0, 1.5));
  EXPECT_EQ(stack.unknown_obstacles().size(), 0u);

  // Non-finite odometry: zero twist, the reason in the message, no planning, no throw.
  VehicleState s = hover_at(Vec3(0, 0, 1.5));
  s.twist_B.v_B.x() = nan;
  const CycleRecord& c = stack.plan(0.0, s);
  EXPECT_FALSE(c.out.planned);
  EXPECT_EQ(c.out.command.v_B, Vec3::Zero());
  EXPECT_EQ(c.out.command.omega_B, Vec3::Zero());
  EXPECT_FALSE(c.out.message.empty());
  EXPECT_TRUE(c.out.transitions_this_step.empty());
}

TEST(AutonomyStack, ProblemsNameTheClusterParametersForTheTracker) {
  AutonomyStackConfig cfg = small_config();
  cfg.threat_source = ThreatSource::Tracker;
  cfg.unknown_obstacles = true;
  AutonomyStack stack(cfg, far_wall(), LocalMapParams{}, 1);
  const auto p = stack.problems();
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NE(p[0].find("cluster_tolerance_m"), std::string::npos) << p[0];
  EXPECT_NE(p[1].find("cluster_min_points"), std::string::npos) << p[1];
  cfg.cluster_tolerance_m = 0.25;
  cfg.cluster_min_points = 3;
  AutonomyStack ok(cfg, far_wall(), LocalMapParams{}, 1);
  EXPECT_TRUE(ok.problems().empty());
  EXPECT_STREQ(to_string(ThreatSource::Tracker), "tracker");
}

TEST(AutonomyStack, TrackedClusterOfTheFramesBecomesAThreat) {
  AutonomyStackConfig cfg = small_config();
  cfg.unknown_obstacles = true;
  cfg.threat_source = ThreatSource::Tracker;
  cfg.cluster_tolerance_m = 0.25;
  cfg.cluster_min_points = 3;
  AutonomyStack stack(cfg, far_wall(), LocalMapParams{}, 1);
  ASSERT_TRUE(stack.problems().empty());
  stack.set_path(straight(0, 10));
  // A block flying -y at 2 m/s, 2 m ahead: one cluster per frame, confirmed after 3 hits.
  for (int k = 0; k < 4; ++k) {
    const double t = 0.1 * k;
    stack.on_depth_frame(t, block(Vec3(2.0, 1.5 - 2.0 * t, 1.5)), Vec3(0.25, 0, 1.5));
  }
  ASSERT_EQ(stack.tracker().tracks().size(), 1u);
  const CycleRecord& c = stack.plan(0.3, hover_at(Vec3(0, 0, 1.5)));
  EXPECT_EQ(c.threats, 1u);
  EXPECT_GT(c.unknown_points, 0u);
}
}  // namespace OMNIDWA_UNITY_ID
