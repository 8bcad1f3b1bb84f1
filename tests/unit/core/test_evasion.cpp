#include <gtest/gtest.h>

#include <cmath>

#include "omnidwa/evasion.hpp"
#include "omnidwa_test_vehicle.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

ThreatMessage threat(const Vec3& p, const Vec3& v, double stamp = 0.0, double radius = 0.1, int id = 1) {
  ThreatMessage m;
  m.p_W = p;
  m.v_W = v;
  m.stamp_s = stamp;
  m.radius_m = radius;
  m.id = id;
  return m;
}

// Points on a sphere of radius r about c (Fibonacci lattice), ~uniform spacing.
std::vector<Vec3> sphere_shell(const Vec3& c, double r, int n) {
  std::vector<Vec3> pts;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double rho = std::sqrt(1.0 - z * z);
    pts.push_back(c + r * Vec3(rho * std::cos(golden * i), rho * std::sin(golden * i), z));
  }
  return pts;
}

// A horizontal square sheet of points at height z, |x|, |y| <= 2, spacing 0.05 m.
std::vector<Vec3> ceiling(double z) {
  std::vector<Vec3> pts;
  for (int i = -40; i <= 40; ++i)
    for (int j = -40; j <= 40; ++j) pts.emplace_back(0.05 * i, 0.05 * j, z);
  return pts;
}

}  // namespace

TEST(Evasion, CpaHeadOn) {
  // Vehicle at the origin flying +x at 1 m/s; obstacle at (10, 0, 0) flying -x at 4 m/s.
  // r = (10, 0, 0), v_rel = (-5, 0, 0): t_cpa = -(r . v_rel)/|v_rel|^2 = 50/25 = 2 s,
  // d_miss = |r + 2 v_rel| = 0 (eq. 10).
  EvasionParams p = test::paper_evasion();
  const auto c = compute_cpa(threat({10, 0, 0}, {-4, 0, 0}), Vec3::Zero(), Vec3(1, 0, 0), 0.0, p, 0.5);
  ASSERT_TRUE(c.valid);
  EXPECT_DOUBLE_EQ(c.t_cpa_s, 2.0);
  EXPECT_NEAR(c.d_miss_m, 0.0, 1e-12);
  EXPECT_EQ(c.r_W, Vec3(10, 0, 0));
  EXPECT_EQ(c.v_rel_W, Vec3(-5, 0, 0));
  EXPECT_DOUBLE_EQ(c.risk_radius_m, 0.6);  // 0.5 + 0.1
  EXPECT_TRUE(c.risk) << "t_cpa = threshold (2 s) is still a risk (inclusive)";
}

TEST(Evasion, CpaCrossing) {
  // Vehicle at the origin at (1, 0, 0) m/s; obstacle at (4, -3, 0) at (0, 1, 0) m/s.
  // r = (4, -3, 0), v_rel = (-1, 1, 0): r . v_rel = -7, |v_rel|^2 = 2 -> t_cpa = 3.5 s;
  // r + 3.5 v_rel = (0.5, 0.5, 0) -> d_miss = sqrt(0.5) = 0.70711 m.
  EvasionParams p = test::paper_evasion();
  const auto c = compute_cpa(threat({4, -3, 0}, {0, 1, 0}), Vec3::Zero(), Vec3(1, 0, 0), 0.0, p, 1.0);
  ASSERT_TRUE(c.valid);
  EXPECT_DOUBLE_EQ(c.t_cpa_s, 3.5);
  EXPECT_NEAR(c.d_miss_m, std::sqrt(0.5), 1e-12);
  EXPECT_FALSE(c.risk) << "t_cpa 3.5 s > threshold 2 s: premature evasion is avoided";
  p.t_cpa_threshold_s = 4.0;
  EXPECT_TRUE(compute_cpa(threat({4, -3, 0}, {0, 1, 0}), Vec3::Zero(), Vec3(1, 0, 0), 0.0, p, 1.0).risk);
}

TEST(Evasion, LatencyCompensation) {
  // The message is 0.5 s old: the obstacle is now at p + 0.5 v = (0, 5, 0) + (1, 0, 0).
  EvasionParams p = test::paper_evasion();
  const auto c = compute_cpa(threat({0, 5, 0}, {2, 0, 0}, /*stamp=*/9.5), Vec3::Zero(), Vec3::Zero(), 10.0, p, 0.5);
  EXPECT_DOUBLE_EQ(c.latency_s, 0.5);
  EXPECT_EQ(c.p_obs_W, Vec3(1, 5, 0));
  EXPECT_EQ(c.r_W, Vec3(1, 5, 0));
  // r . v_rel = 2 > 0: it moves away, t_cpa = -2/4 = -0.5 s: already past, no risk.
  EXPECT_DOUBLE_EQ(c.t_cpa_s, -0.5);
  EXPECT_FALSE(c.risk);
  // A head-on threat reported 0.5 s late is 2 m closer: t_cpa 2.5 s -> 2.0 s (risk).
  const auto late = compute_cpa(threat({10, 0, 0}, {-4, 0, 0}, 9.5), Vec3::Zero(), Vec3::Zero(), 10.0, p, 0.5);
  EXPECT_DOUBLE_EQ(late.t_cpa_s, 2.0);
  EXPECT_TRUE(late.risk);
  const auto fresh = compute_cpa(threat({10, 0, 0}, {-4, 0, 0}, 10.0), Vec3::Zero(), Vec3::Zero(), 10.0, p, 0.5);
  EXPECT_DOUBLE_EQ(fresh.t_cpa_s, 2.5);
  EXPECT_FALSE(fresh.risk);
}

TEST(Evasion, NoRiskWhenTooEarlyOrPast) {
  EvasionParams p = test::paper_evasion();  // threshold 2 s
  // Head-on from 10.5 m at 5 m/s closing: t_cpa = 2.1 s > 2 s.
  EXPECT_FALSE(compute_cpa(threat({10.5, 0, 0}, {-4, 0, 0}), Vec3::Zero(), Vec3(1, 0, 0), 0.0, p, 0.5).risk);
  // Behind the vehicle and receding: t_cpa = -(-2 * -3)/9 < 0.
  const auto past = compute_cpa(threat({-2, 0, 0}, {-3, 0, 0}), Vec3::Zero(), Vec3::Zero(), 0.0, p, 0.5);
  EXPECT_LT(past.t_cpa_s, 0.0);
  EXPECT_FALSE(past.risk);
  // No relative motion: t_cpa = 0, d_miss = |r|; risk only if already overlapping.
  const auto still = compute_cpa(threat({0.5, 0, 0}, {1, 0, 0}), Vec3::Zero(), Vec3(1, 0, 0), 0.0, p, 0.5);
  EXPECT_EQ(still.t_cpa_s, 0.0);
  EXPECT_DOUBLE_EQ(still.d_miss_m, 0.5);
  EXPECT_TRUE(still.risk);  // 0.5 < 0.5 + 0.1
}

TEST(Evasion, RiskBoundaryOnTheMissDistance) {
  // Vehicle still at the origin; obstacle at (2, -4, 0) at (0, 2, 0) m/s:
  // t_cpa = -((2,-4,0).(0,2,0))/4 = 2 s, d_miss = |(2, 0, 0)| = 2 m exactly.
  EvasionParams p = test::paper_evasion();
  const ThreatMessage th = threat({2, -4, 0}, {0, 2, 0}, 0.0, /*radius=*/0.5);
  const auto c = compute_cpa(th, Vec3::Zero(), Vec3::Zero(), 0.0, p, 1.5);
  EXPECT_DOUBLE_EQ(c.t_cpa_s, 2.0);
  EXPECT_DOUBLE_EQ(c.d_miss_m, 2.0);
  EXPECT_FALSE(c.risk) << "d_miss = r_bounding + r_obstacle is not a risk (strict <)";
  p.safety_margin_m = 1e-9;
  EXPECT_TRUE(compute_cpa(th, Vec3::Zero(), Vec3::Zero(), 0.0, p, 1.5).risk);
  p.safety_margin_m = 0.0;
  EXPECT_TRUE(compute_cpa(th, Vec3::Zero(), Vec3::Zero(), 0.0, p, 1.5 + 1e-9).risk);
}

TEST(Evasion, NonFiniteThreatIsInvalid) {
  EvasionParams p = test::paper_evasion();
  ThreatMessage th = threat({1, 0, 0}, {-1, 0, 0});
  th.v_W.y() = std::nan("");
  EXPECT_FALSE(th.is_valid());
  EXPECT_FALSE(th.validate().empty());
  const auto c = compute_cpa(th, Vec3::Zero(), Vec3::Zero(), 0.0, p, 0.5);
  EXPECT_FALSE(c.valid);
  EXPECT_FALSE(c.risk);
  th = threat({1, 0, 0}, {-1, 0, 0}, 0.0, -0.1);
  ASSERT_EQ(th.validate().size(), 1u);
  EXPECT_NE(th.validate()[0].find("radius_m must be finite and >= 0, got -0.1"), std::string::npos);
  EXPECT_FALSE(compute_cpa(threat({1, 0, 0}, {-1, 0, 0}), Vec3::Zero(), Vec3::Zero(), INFINITY, p, 0.5).valid);
}

TEST(Evasion, OptimalDirectionHandMade) {
  EvasionParams p = test::paper_evasion();
  // v = (0, 2, 0), r = (2, -4, 0): v x r = (2*0 - 0*(-4), 0*2 - 0*0, 0*(-4) - 2*2) = (0, 0, -4).
  EXPECT_NEAR((evasion_direction({0, 2, 0}, {2, -4, 0}, p) - Vec3(0, 0, -1)).norm(), 0.0, 1e-15);
  // v = (1, 0, 0), r = (0, 0, 2): v x r = (0, -2, 0).
  EXPECT_NEAR((evasion_direction({1, 0, 0}, {0, 0, 2}, p) - Vec3(0, -1, 0)).norm(), 0.0, 1e-15);
  // v = (-3, 0, 0), r = (3, -0.2, 0): v x r = (0, 0, 0.6) -> +z.
  EXPECT_NEAR((evasion_direction({-3, 0, 0}, {3, -0.2, 0}, p) - Vec3(0, 0, 1)).norm(), 0.0, 1e-15);
}

TEST(Evasion, ParallelCaseGivesAUnitPerpendicular) {
  EvasionParams p = test::paper_evasion();
  // Head-on along x: the perpendicular closest to +z is +z itself.
  const Vec3 e = evasion_direction({-3, 0, 0}, {3, 0, 0}, p);
  EXPECT_NEAR(e.norm(), 1.0, 1e-15);
  EXPECT_NEAR(e.dot(Vec3(-1, 0, 0)), 0.0, 1e-15);
  EXPECT_NEAR((e - Vec3(0, 0, 1)).norm(), 0.0, 1e-15);
  // Head-on along a slanted direction: normalise(z - (z.a) a), a = (1, 0, 1)/sqrt2:
  // z - a/sqrt2 = (-0.5, 0, 0.5) -> (-1, 0, 1)/sqrt2.
  const Vec3 s = evasion_direction({-1, 0, -1}, {2, 0, 2}, p);
  EXPECT_NEAR((s - Vec3(-1, 0, 1) / std::sqrt(2.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.dot(Vec3(1, 0, 1)), 0.0, 1e-12);
  // Falling straight down onto the vehicle: the axis is vertical -> +x.
  EXPECT_NEAR((evasion_direction({0, 0, -2}, {0, 0, 5}, p) - Vec3(1, 0, 0)).norm(), 0.0, 1e-15);
  // A threat that does not move: perpendicular to r (axis r^), closest to +z.
  const Vec3 r(1, 1, 0);
  const Vec3 st = evasion_direction(Vec3::Zero(), r, p);
  EXPECT_NEAR(st.norm(), 1.0, 1e-15);
  EXPECT_NEAR(st.dot(r), 0.0, 1e-15);
  EXPECT_NEAR((st - Vec3(0, 0, 1)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((evasion_axis(Vec3::Zero(), r, p) - r.normalized()).norm(), 0.0, 1e-15);
  // Nearly parallel beyond the tolerance still uses the paper's formula.
  const Vec3 np = evasion_direction({-3, 0, 0}, {3, 1e-3, 0}, p);
  EXPECT_NEAR((np - Vec3(0, 0, -1)).norm(), 0.0, 1e-12);
}

TEST(Evasion, CandidateSetCountNormOrder) {
  EXPECT_EQ(candidate_count(M_PI / 4), 8);
  EXPECT_EQ(candidate_count(M_PI / 3), 6);
  EXPECT_EQ(candidate_count(50.0 * M_PI / 180.0), 7);  // floor(7.2)
  EXPECT_EQ(candidate_count(2 * M_PI), 1);
  // Order 0, +s, -s, +2s, -2s, +3s, -3s, +4s (= pi, once).
  const double s = M_PI / 4;
  const double expected[8] = {0, s, -s, 2 * s, -2 * s, 3 * s, -3 * s, 4 * s};
  for (int k = 0; k < 8; ++k) EXPECT_DOUBLE_EQ(candidate_angle(k, s), expected[k]) << k;

  // e_opt = +z, axis v^ = -x (the threat flies -x). Rotating +z about -x by +45 deg:
  // z cos + (-x cross z) sin = z cos + y sin -> (0, .707, .707); +90 -> +y; 180 -> -z.
  const Vec3 axis(-1, 0, 0);
  std::vector<Vec3> c;
  candidate_directions(Vec3(0, 0, 1), axis, s, c);
  ASSERT_EQ(c.size(), 8u);
  const double h = std::sqrt(0.5);
  const Vec3 hand[8] = {{0, 0, 1},  {0, h, h},   {0, -h, h}, {0, 1, 0},
                        {0, -1, 0}, {0, h, -h},  {0, -h, -h}, {0, 0, -1}};
  for (int k = 0; k < 8; ++k) {
    EXPECT_NEAR(c[k].norm(), 1.0, 1e-14) << k;
    EXPECT_NEAR(c[k].dot(axis), 0.0, 1e-14) << k;
    EXPECT_NEAR((c[k] - hand[k]).norm(), 0.0, 1e-14) << k;
  }
  // A general axis: all unit, all perpendicular, pairwise angles as documented.
  const Vec3 v = Vec3(1, 2, -0.5).normalized();
  const Vec3 e = evasion_direction(v, Vec3(0.3, -1, 2), test::paper_evasion());
  candidate_directions(e, v, s, c);
  for (int k = 0; k < 8; ++k) {
    EXPECT_NEAR(c[k].norm(), 1.0, 1e-14);
    EXPECT_NEAR(c[k].dot(v), 0.0, 1e-14);
    EXPECT_NEAR(std::acos(std::clamp(c[k].dot(e), -1.0, 1.0)), std::abs(expected[k]), 1e-7) << k;
    // The sign of the rotation: (e x c_k) . v = sin(angle_k).
    EXPECT_NEAR(e.cross(c[k]).dot(v), std::sin(expected[k]), 1e-14) << k;
  }
}

TEST(Evasion, ManoeuvreRespectsTheLimits) {
  Limits lim;
  lim.velocity_max = {0.5, 1.0, 1.0, 1, 1, 1};
  lim.acceleration_max = {0.5, 2.0, 1.0, 1, 1, 1};
  EvasionParams p = test::paper_evasion();  // 1 m/s, 1 s
  // Along body x (identity orientation): speed capped at vx max 0.5, accel at ax max 0.5:
  // ramp 1 s, p(1) = 0.5 * 0.5 * 1^2 = 0.25 m.
  const auto m = make_evasion_manoeuvre(Pose{}, Vec3::Zero(), Vec3(1, 0, 0), lim, p);
  EXPECT_DOUBLE_EQ(m.v_target_W.x(), 0.5);
  EXPECT_DOUBLE_EQ(m.accel_mps2, 0.5);
  EXPECT_DOUBLE_EQ(m.ramp_time_s, 1.0);
  EXPECT_NEAR(m.pose(1.0).p_W.x(), 0.25, 1e-15);
  EXPECT_NEAR(m.velocity_W(0.5).x(), 0.25, 1e-15);
  // Diagonal x-y: e_B = (.707, .707, 0): speed min(1, 0.5/.707) = 0.7071, accel along it
  // min(0.5/.707, 2/.707) = 0.7071 -> ramp 1 s; body vx stays <= 0.5 and ax <= 0.5.
  const Vec3 d = Vec3(1, 1, 0).normalized();
  const auto md = make_evasion_manoeuvre(Pose{}, Vec3::Zero(), d, lim, p);
  EXPECT_NEAR(md.v_target_W.x(), 0.5, 1e-12);
  EXPECT_NEAR(md.accel_mps2 * d.x(), 0.5, 1e-12);
  // Rotated vehicle (yaw 90 deg): world x is body -y, limited at 1 m/s and 2 m/s^2.
  Pose T;
  T.q_W_B = Quat(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
  const auto mr = make_evasion_manoeuvre(T, Vec3::Zero(), Vec3(1, 0, 0), lim, p);
  EXPECT_NEAR(mr.v_target_W.x(), 1.0, 1e-12);
  EXPECT_NEAR(mr.accel_mps2, 2.0, 1e-12);
  EXPECT_NEAR(mr.ramp_time_s, 0.5, 1e-12);
  // p(1) = 0.5 * 2 * 0.5^2 + 1 * 0.5 = 0.75 m; orientation held.
  EXPECT_NEAR(mr.pose(1.0).p_W.x(), 0.75, 1e-12);
  EXPECT_NEAR(rotation_angle(mr.pose(1.0).q_W_B, T.q_W_B), 0.0, 1e-12);
  // From a current velocity opposite to e: ramps through zero.
  const auto mo = make_evasion_manoeuvre(Pose{}, Vec3(0, -1, 0), Vec3(0, 1, 0), lim, p);
  EXPECT_NEAR(mo.ramp_time_s, 1.0, 1e-12);  // dv = 2 m/s at 2 m/s^2
  EXPECT_NEAR(mo.pose(1.0).p_W.y(), 0.0, 1e-12);  // -1*1 + 0.5*2*1
}

TEST(Evasion, StaticWallBlocksTheFirstCandidate) {
  const VehicleModel v = test::omnicopter();
  EvasionPlanner planner(v, test::paper_evasion());
  ASSERT_TRUE(planner.problems().empty());
  // Threat from +x flying -x, passing 0.2 m to the -y side: r = (3, -0.2, 0),
  // v x r = (0, 0, 0.6): e_opt = +z, axis -x; candidates as in CandidateSetCountNormOrder.
  // A ceiling at z = 0.6: the big spheres' top is at 0.291 + 0.05 = 0.341 m. Climbing at
  // 1 m/s^2, the centre (0, +-0.1175, z) comes within 0.341 of the ceiling point
  // (0, 0.1, 0.6) when z > 0.6 - sqrt(0.341^2 - 0.0175^2) = 0.25945, i.e.
  // 0.5 t^2 > 0.25945 -> t > 0.7204 s: first colliding sample t = 0.75 s, index 14.
  // Candidates 1 and 2 climb by 0.5 * 0.707 = 0.354 m > 0.259 m: blocked too. Candidate 3
  // (+y, level) is free.
  KdTreeMap wall(ceiling(0.6));
  const ThreatMessage th = threat({3, -0.2, 0}, {-3, 0, 0});
  const auto plan = planner.plan(Pose{}, Twist{}, th, 0.0, &wall, nullptr);
  ASSERT_EQ(plan.status, EvasionPlan::Status::Evade) << plan.message;
  EXPECT_TRUE(plan.cpa.risk);
  EXPECT_EQ(plan.chosen, 3);
  ASSERT_EQ(plan.candidates.size(), 4u);
  EXPECT_FALSE(plan.candidates[0].collision_free);
  EXPECT_EQ(plan.candidates[0].first_colliding_sample, 14);
  EXPECT_FALSE(plan.candidates[0].blocked_by_unknown);
  EXPECT_FALSE(plan.candidates[1].collision_free);
  EXPECT_FALSE(plan.candidates[2].collision_free);
  EXPECT_TRUE(plan.candidates[3].collision_free);
  EXPECT_NEAR((plan.direction_W - Vec3(0, 1, 0)).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(plan.duration_s, 1.0);
  ASSERT_EQ(plan.trajectory.size(), 20u);  // 1 s every 0.05 s
  EXPECT_NEAR((plan.trajectory.back().p_W - Vec3(0, 0.5, 0)).norm(), 0.0, 1e-12);
  // The same wall given as unknown obstacles blocks the same candidates.
  const auto pu = planner.plan(Pose{}, Twist{}, th, 0.0, nullptr, &wall);
  EXPECT_EQ(pu.chosen, 3);
  EXPECT_TRUE(pu.candidates[0].blocked_by_unknown);
  // Without the wall, candidate 0 (+z) is taken.
  const auto free = planner.plan(Pose{}, Twist{}, th, 0.0, nullptr, nullptr);
  EXPECT_EQ(free.chosen, 0);
  EXPECT_NEAR((free.direction_W - Vec3(0, 0, 1)).norm(), 0.0, 1e-12);
}

// Beyond the paper (through_cpa): the manoeuvre lasts until cpa_margin_s past the CPA, within
// [evasion_duration_s, max_duration_s], and is checked over all of it: a wall the paper's 1 s
// manoeuvre never reaches blocks the longer one.
TEST(Evasion, ThroughCpaLastsPastTheCpaAndIsCheckedOverIt) {
  const VehicleModel v = test::omnicopter();
  EvasionParams p = test::paper_evasion();
  p.through_cpa = true;
  EvasionPlanner planner(v, p);
  ASSERT_TRUE(planner.problems().empty());
  // t_cpa = 3 / 2 = 1.5 s: duration 1.5 + 0.5 = 2 s; e_opt = +z as above.
  const ThreatMessage th = threat({3, -0.2, 0}, {-2, 0, 0});
  const auto plan = planner.plan(Pose{}, Twist{}, th, 0.0, nullptr, nullptr);
  ASSERT_EQ(plan.status, EvasionPlan::Status::Evade) << plan.message;
  EXPECT_NEAR(plan.cpa.t_cpa_s, 1.5, 1e-12);
  EXPECT_EQ(plan.chosen, 0);
  EXPECT_DOUBLE_EQ(plan.duration_s, 2.0);
  ASSERT_EQ(plan.trajectory.size(), 40u);
  // +z at 1 m/s after a 1 s ramp at 1 m/s^2: 0.5 m at 1 s, 1.5 m at 2 s.
  EXPECT_NEAR(plan.trajectory.back().p_W.z(), 1.5, 1e-9);
  // A ceiling at z = 1.5: the 1 s manoeuvre (0.5 m up) and its braking stay clear of it, the
  // 2 s one does not, so +z is blocked and the level +y candidate is flown instead.
  KdTreeMap high(ceiling(1.5));
  EvasionPlanner paper(v, test::paper_evasion());
  EXPECT_EQ(paper.plan(Pose{}, Twist{}, th, 0.0, &high, nullptr).chosen, 0);
  const auto blocked = planner.plan(Pose{}, Twist{}, th, 0.0, &high, nullptr);
  EXPECT_FALSE(blocked.candidates[0].collision_free);
  EXPECT_GT(blocked.candidates[0].first_colliding_sample, 20);
  EXPECT_NE(blocked.chosen, 0);
  // A late threat never shortens the manoeuvre below evasion_duration_s, an early one is capped.
  EXPECT_DOUBLE_EQ(planner.plan(Pose{}, Twist{}, threat({1.2, -0.2, 0}, {-3, 0, 0}), 0.0, nullptr, nullptr).duration_s, 1.0);
  p.max_duration_s = 1.2;
  EXPECT_DOUBLE_EQ(EvasionPlanner(v, p).plan(Pose{}, Twist{}, th, 0.0, nullptr, nullptr).duration_s, 1.2);
}

TEST(Evasion, AllCandidatesBlockedAborts) {
  const VehicleModel v = test::omnicopter();
  EvasionPlanner planner(v, test::paper_evasion());
  // A shell of radius 0.7 m around the vehicle. An inflated sphere (centre c, radius r)
  // touches it iff 0.7 - r < |c| < 0.7 + r. Now: arms |c| = 0.45 < 0.53, big spheres
  // |c| = 0.1175 < 0.359: clear. A 0.5 m move in any direction carries some sphere centre
  // into that band (sampled every <= 0.05 m): every candidate is blocked.
  KdTreeMap shell(sphere_shell(Vec3::Zero(), 0.7, 4000));
  CollisionChecker cc(v);
  ASSERT_FALSE(cc.pose_collides(Pose{}, shell));
  const auto plan = planner.plan(Pose{}, Twist{}, threat({3, -0.2, 0}, {-3, 0, 0}), 0.0, &shell, nullptr);
  EXPECT_EQ(plan.status, EvasionPlan::Status::Aborted);
  EXPECT_EQ(plan.chosen, -1);
  ASSERT_EQ(plan.candidates.size(), 8u);
  for (const auto& c : plan.candidates) EXPECT_FALSE(c.collision_free);
  EXPECT_EQ(plan.message, "all 8 candidates blocked");
  // Diagnostic: the threat passes on the -y side (y = -0.2), so candidate 3 (+y, away from
  // its line) keeps more separation than candidate 4 (-y, toward it): at t = 1 s the
  // vehicle is 0.5 m out and the threat at (0, -0.2, 0): 0.7 m vs 0.3 m.
  EXPECT_GT(plan.candidates[3].min_threat_distance_m, plan.candidates[4].min_threat_distance_m + 0.3);
  EXPECT_LE(plan.candidates[4].min_threat_distance_m, 0.3 + 1e-12);
  EXPECT_EQ(evasion_command(plan, Pose{}, 0.5).v_B, Vec3::Zero());
}

TEST(Evasion, NoThreatAndInvalidInput) {
  EvasionPlanner planner(test::omnicopter(), test::paper_evasion());
  const auto none = planner.plan(Pose{}, Twist{}, threat({3, 5, 0}, {-3, 0, 0}), 0.0, nullptr, nullptr);
  EXPECT_EQ(none.status, EvasionPlan::Status::NoThreat);
  EXPECT_TRUE(none.candidates.empty());
  Pose bad;
  bad.p_W.x() = std::nan("");
  EXPECT_EQ(planner.plan(bad, Twist{}, threat({3, 0, 0}, {-3, 0, 0}), 0.0, nullptr, nullptr).status,
            EvasionPlan::Status::InvalidInput);
  ThreatMessage th = threat({3, 0, 0}, {-3, 0, 0});
  th.covariance(2, 2) = INFINITY;
  const auto pi = planner.plan(Pose{}, Twist{}, th, 0.0, nullptr, nullptr);
  EXPECT_EQ(pi.status, EvasionPlan::Status::InvalidInput);
  EXPECT_NE(pi.message.find("covariance"), std::string::npos);
  EvasionParams p = test::paper_evasion();
  p.sample_dt_s = 0.0;
  EvasionPlanner broken(test::omnicopter(), p);
  ASSERT_FALSE(broken.problems().empty());
  EXPECT_NE(broken.problems()[0].find("evasion.sample_dt_s must be in [0.001, 1], got 0"), std::string::npos);
  EXPECT_EQ(broken.plan(Pose{}, Twist{}, threat({3, 0, 0}, {-3, 0, 0}), 0.0, nullptr, nullptr).status,
            EvasionPlan::Status::InvalidInput);
}

TEST(Evasion, CommandFollowsTheChosenDirectionInTheBodyFrame) {
  EvasionPlanner planner(test::omnicopter(), test::paper_evasion());
  // Vehicle yawed by 90 deg: body +x is world +y, body +y is world -x.
  Pose T;
  T.q_W_B = Quat(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
  KdTreeMap wall(ceiling(0.6));
  const auto plan = planner.plan(T, Twist{}, threat({3, -0.2, 0}, {-3, 0, 0}), 0.0, &wall, nullptr);
  ASSERT_EQ(plan.status, EvasionPlan::Status::Evade);
  ASSERT_EQ(plan.chosen, 3);  // +y in the world
  // At t = 0.4 s of a 1 m/s^2 ramp: 0.4 m/s along world +y = body +x.
  const Twist c = evasion_command(plan, T, 0.4);
  EXPECT_NEAR((c.v_B - Vec3(0.4, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(c.omega_B, Vec3::Zero());
  // Past the duration the command holds the final velocity, 1 m/s.
  EXPECT_NEAR((evasion_command(plan, T, 5.0).v_B - Vec3(1, 0, 0)).norm(), 0.0, 1e-12);
  // Commanded for a vehicle that has since yawed back to identity: world +y = body +y.
  EXPECT_NEAR((evasion_command(plan, Pose{}, 0.4).v_B - Vec3(0, 0.4, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(evasion_command(plan, T, std::nan("")).v_B, Vec3::Zero());
}
}  // namespace OMNIDWA_UNITY_ID
