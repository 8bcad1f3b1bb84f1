// What the planner and the evasion do when the normal answer is "nothing is feasible" (issue 13,
// beyond the paper): margin recovery (back out of the inflation margin), the emergency brake,
// the partial evasion when every candidate is blocked in full, and the farthest-candidate choice.
#include <gtest/gtest.h>

#include <cmath>

#include "omnidwa/collision.hpp"
#include "omnidwa/evasion.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa_test_support.hpp"
#include "omnidwa_test_vehicle.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

// A wall of points in the plane y = y0, x in [-3, 3], z in [0, 3], 2.5 cm apart.
std::vector<Vec3> wall_y(double y0) {
  std::vector<Vec3> pts;
  for (int i = -120; i <= 120; ++i)
    for (int k = 0; k <= 120; ++k) pts.push_back(Vec3(0.025 * i, y0, 0.025 * k));
  return pts;
}

VehicleState hover_at(const Vec3& p) {
  VehicleState s;
  s.T_W_B.p_W = p;
  return s;
}

ThreatMessage threat(const Vec3& p, const Vec3& v, int id = 1, double radius = 0.25) {
  ThreatMessage m;
  m.p_W = p;
  m.v_W = v;
  m.radius_m = radius;
  m.id = id;
  return m;
}

}  // namespace

// The vehicle hovers 2 cm (bare) from a wall on its +y side, inside the 5 cm inflation margin:
// without margin recovery every rollout is rejected; with it the planner flies, never closer to
// the wall than the start, and says so.
TEST(MarginRecovery, BacksOutOfTheInflationMarginAndNeverCloser) {
  const VehicleModel v = test::omnicopter();
  CollisionChecker bare(v);
  KdTreeMap wall(wall_y(0.0));
  // The body's farthest +y extent is a rotor sphere; put its bare surface 2 cm from the wall.
  VehicleState s = hover_at(Vec3(1.0, -1.0, 1.5));
  const double d_far = bare.bare_clearance(s.T_W_B, wall);
  s.T_W_B.p_W.y() += d_far - 0.02;
  const double d0 = bare.bare_clearance(s.T_W_B, wall);  // ~0.02 (the points are a 2.5 cm grid)
  ASSERT_GT(d0, 0.01);
  ASSERT_LT(d0, 0.04);
  const GlobalPath path = test::straight_path(0.0, 8.0);  // along x at y = 0 (through the wall's side)

  PlannerConfig off;
  off.sampler.samples = 300;
  off.margin_recovery = false;
  off.emergency_brake = EmergencyBrake::Window;
  Planner p_off(v, off);
  Rng r0(5);
  const PlanResult a = p_off.plan(s, path, {&wall, nullptr}, r0);
  EXPECT_EQ(a.status, PlanStatus::NoFeasibleTrajectory);
  EXPECT_EQ(a.counts.feasible, 0u);
  EXPECT_FALSE(a.margin_recovery);

  PlannerConfig on = off;
  on.margin_recovery = true;
  Planner p_on(v, on);
  Rng r1(5);
  const PlanResult b = p_on.plan(s, path, {&wall, nullptr}, r1);
  ASSERT_EQ(b.status, PlanStatus::Ok);
  EXPECT_TRUE(b.margin_recovery);
  EXPECT_NEAR(b.effective_inflation_m, d0 - 1e-3, 1e-12);
  for (const Pose& pose : b.best_rollout) EXPECT_GT(bare.bare_clearance(pose, wall), b.effective_inflation_m);

  // Outside the margin nothing changes: the same decision as with recovery off.
  VehicleState far = s;
  far.T_W_B.p_W.y() -= 0.5;
  Rng r2(5), r3(5);
  const PlanResult c_off = p_off.plan(far, path, {&wall, nullptr}, r2);
  const PlanResult c_on = p_on.plan(far, path, {&wall, nullptr}, r3);
  EXPECT_FALSE(c_on.margin_recovery);
  EXPECT_EQ(c_on.effective_inflation_m, v.inflation_m);
  EXPECT_TRUE(test::same_bits(c_on.command.v_B.x(), c_off.command.v_B.x()));
  EXPECT_TRUE(test::same_bits(c_on.command.v_B.y(), c_off.command.v_B.y()));
  EXPECT_EQ(c_on.best_index, c_off.best_index);
}

// Bare spheres already inside an obstacle: the inflation drops to 0, and only commands whose
// every pose clears the bare spheres (out of the obstacle) pass.
TEST(MarginRecovery, BarePenetrationAdmitsOnlyWayOut) {
  const VehicleModel v = test::omnicopter();
  KdTreeMap wall(wall_y(0.0));
  CollisionChecker bare(v);
  VehicleState s = hover_at(Vec3(1.0, -1.0, 1.5));
  s.T_W_B.p_W.y() += bare.bare_clearance(s.T_W_B, wall) + 0.01;  // 1 cm inside the wall
  ASSERT_LT(bare.bare_clearance(s.T_W_B, wall), 0.0);
  PlannerConfig c;
  c.sampler.samples = 200;
  Planner p(v, c);
  Rng r(2);
  const PlanResult out = p.plan(s, test::straight_path(0.0, 8.0), {&wall, nullptr}, r);
  EXPECT_TRUE(out.margin_recovery);
  EXPECT_EQ(out.effective_inflation_m, 0.0);
  ASSERT_EQ(out.status, PlanStatus::Ok);
  for (const Pose& pose : out.best_rollout) EXPECT_GT(bare.bare_clearance(pose, wall), 0.0);
  EXPECT_LT(out.command.v_B.y(), 0.0);  // the only way out is away from the wall
}

// Nothing feasible: Stop commands the zero twist, Window the dynamic window's twist closest to
// zero (which, moving at 0.8 m/s, still moves).
TEST(EmergencyBrake, StopIsTheZeroTwistWindowIsTheDynamicWindows) {
  const VehicleModel v = test::omnicopter();
  KdTreeMap wall(wall_y(0.0));
  CollisionChecker bare(v);
  VehicleState s = hover_at(Vec3(1.0, -1.0, 1.5));
  s.T_W_B.p_W.y() += bare.bare_clearance(s.T_W_B, wall) + 0.01;  // in collision: nothing feasible
  s.twist_B.v_B = Vec3(0.8, 0.0, 0.0);
  for (EmergencyBrake b : {EmergencyBrake::Stop, EmergencyBrake::Window}) {
    PlannerConfig c;
    c.sampler.samples = 100;
    c.margin_recovery = false;  // nothing feasible
    c.emergency_brake = b;
    Planner p(v, c);
    Rng r(1);
    const PlanResult out = p.plan(s, test::straight_path(0.0, 8.0), {&wall, nullptr}, r);
    ASSERT_EQ(out.status, PlanStatus::NoFeasibleTrajectory);
    if (b == EmergencyBrake::Stop) {
      EXPECT_EQ(out.command.v_B, Vec3::Zero());
      EXPECT_EQ(out.command.omega_B, Vec3::Zero());
    } else {
      EXPECT_NEAR(out.command.v_B.x(), 0.8 - v.limits.acceleration_max[0] * c.period_s, 1e-12);
    }
    EXPECT_EQ(emergency_brake_command(c, out.window).v_B, out.command.v_B);
  }
}

// A corridor 1.6 m wide (walls at y = +-0.8 + the vehicle's reach) under a low ceiling and over
// a floor: a head-on threat, every candidate's full manoeuvre (about 0.5 m at 1 m/s) plus
// braking (0.5 m) hits a wall, floor or ceiling. Without the fallback the evasion aborts; with it
// the vehicle flies the cut-short manoeuvre that keeps it farthest from the threat, and that
// manoeuvre and its braking are collision-free.
TEST(PartialEvasion, CutShortManoeuvreWhenEveryCandidateIsBlockedInFull) {
  const VehicleModel v = test::omnicopter();
  std::vector<Vec3> pts;
  for (int i = -60; i <= 60; ++i)
    for (int k = -24; k <= 24; ++k) {
      const double x = 0.05 * i, t = 0.05 * k;
      pts.push_back(Vec3(x, -1.4, 1.5 + t));  // side walls
      pts.push_back(Vec3(x, 1.4, 1.5 + t));
      pts.push_back(Vec3(x, 1.4 * t / 1.2, 1.5 - 0.85));  // floor and ceiling, |y| <= 1.4
      pts.push_back(Vec3(x, 1.4 * t / 1.2, 1.5 + 0.85));
    }
  KdTreeMap map(pts);
  const Pose T(Vec3(0, 0, 1.5), Quat::Identity());
  CollisionChecker checker(v);
  ASSERT_FALSE(checker.pose_collides(T, map));
  const ThreatMessage th = threat(Vec3(3.5, 0.05, 1.5), Vec3(-2.0, 0, 0));

  EvasionParams ep;
  ep.partial_fallback = false;
  EvasionPlanner off(v, ep);
  const EvasionPlan a = off.plan(T, Twist{}, th, 0.0, &map, nullptr);
  ASSERT_EQ(a.status, EvasionPlan::Status::Aborted) << a.message;

  ep.partial_fallback = true;
  EvasionPlanner on(v, ep);
  const EvasionPlan b = on.plan(T, Twist{}, th, 0.0, &map, nullptr);
  ASSERT_EQ(b.status, EvasionPlan::Status::Evade) << b.message;
  EXPECT_TRUE(b.partial);
  EXPECT_GT(b.duration_s, 0.0);
  EXPECT_LT(b.duration_s, ep.evasion_duration_s);
  EXPECT_NE(b.message.find("partial evasion"), std::string::npos);
  for (const Pose& p : b.trajectory) EXPECT_FALSE(checker.pose_collides(p, map));
  // Its braking (at the limits, from the cut-short end velocity) is free too.
  const Vec3 v_end = b.manoeuvre.velocity_W(b.duration_s);
  const double speed = v_end.norm();
  ASSERT_GT(speed, 0.0);
  const double acc = 1.0;  // every linear limit is 1 m/s^2: the largest rate along any direction is >= 1
  for (double tau = 0.0; tau <= speed / acc; tau += 0.01) {
    Pose P = b.manoeuvre.pose(b.duration_s);
    P.p_W += v_end * tau - 0.5 * acc * (v_end / speed) * tau * tau;
    EXPECT_FALSE(checker.pose_collides(P, map)) << tau;
  }
  // And it moves the vehicle off the threat's line (the sphere passes along y = 0.05, z = 1.5).
  const Vec3 end = b.trajectory.back().p_W;
  EXPECT_GT(std::hypot(end.y() - 0.05, end.z() - 1.5), 0.05);
}

// In the open, several candidates are free; First takes e_opt (index 0), Farthest the one whose
// manoeuvre and stop keep farthest from the threat. Here the threat also drifts towards +z, so
// e_opt's side (the paper's formula) is not the best one to take.
TEST(EvasionChoice, FarthestPicksTheLargestMissDistanceFirstTakesTheOrder) {
  const VehicleModel v = test::omnicopter();
  const Pose T(Vec3(0, 0, 1.5), Quat::Identity());
  const ThreatMessage th = threat(Vec3(3.0, 0.0, 1.2), Vec3(-2.0, 0.0, 0.3));
  EvasionParams ep;
  ep.choice = EvasionChoice::First;
  const EvasionPlan first = EvasionPlanner(v, ep).plan(T, Twist{}, th, 0.0, nullptr, nullptr);
  ASSERT_EQ(first.status, EvasionPlan::Status::Evade);
  EXPECT_EQ(first.chosen, 0);
  ep.choice = EvasionChoice::Farthest;
  const EvasionPlan far = EvasionPlanner(v, ep).plan(T, Twist{}, th, 0.0, nullptr, nullptr);
  ASSERT_EQ(far.status, EvasionPlan::Status::Evade);
  EXPECT_FALSE(far.partial);
  EXPECT_EQ(far.candidates.size(), static_cast<std::size_t>(candidate_count(ep.candidate_step_rad)));  // all simulated
  // Its chosen direction's end is farther from the threat's path than e_opt's.
  auto miss_at_end = [&](const EvasionPlan& p) {
    const Vec3 q = p.trajectory.back().p_W;
    const double t = ep.evasion_duration_s;
    return (q - (th.p_W + th.v_W * t)).norm();
  };
  EXPECT_NE(far.chosen, 0);
  EXPECT_GT(miss_at_end(far), miss_at_end(first));
}
}  // namespace OMNIDWA_UNITY_ID
