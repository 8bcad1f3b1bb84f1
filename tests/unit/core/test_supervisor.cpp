#include <gtest/gtest.h>

#include <cmath>

#include "omnidwa/supervisor.hpp"
#include "omnidwa_test_support.hpp"
#include "omnidwa_test_vehicle.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

GlobalPath straight(double x0, double x1) { return test::straight_path(x0, x1); }

PlannerConfig small_planner() {
  PlannerConfig c;
  c.sampler.samples = 200;
  return c;
}

ThreatMessage threat(const Vec3& p, const Vec3& v, double stamp, int id, double radius = 0.1) {
  ThreatMessage m;
  m.p_W = p;
  m.v_W = v;
  m.stamp_s = stamp;
  m.radius_m = radius;
  m.id = id;
  return m;
}

// Perfect velocity tracking: the vehicle flies the commanded body twist for dt.
void fly(VehicleState& s, const Twist& cmd, double dt) {
  s.T_W_B = integrate_twist(s.T_W_B, cmd, dt);
  s.twist_B = cmd;
}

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

}  // namespace

TEST(Supervisor, ThreatOnACollisionCourseEvadesThenResumesThePath) {
  Supervisor sup(test::omnicopter(), small_planner(), test::paper_evasion(), test::paper_supervisor());
  ASSERT_TRUE(sup.problems().empty());
  const GlobalPath path = straight(0, 10);
  VehicleState s;
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  Rng rng(3);
  // Threat id 7 at (0.3, 2, 1.5) flying -y at 4 m/s toward the hovering vehicle:
  // r = (0.3, 2, 0), v_rel = (0, -4, 0): t_cpa = 8/16 = 0.5 s, d_miss = |(0.3, 0, 0)| = 0.3 m
  // < r_bounding (0.570) + 0.1: risk. e_opt = v x r = (0, 0, 1.2) -> climb (+z), free here.
  auto threat_at = [](double t) { return threat(Vec3(0.3, 2.0 - 4.0 * t, 1.5), Vec3(0, -4, 0), t, 7); };
  const double dt = 0.2;

  auto out = sup.step(0.0, s, path, {}, {threat_at(0.0)}, rng);
  ASSERT_EQ(out.transitions_this_step.size(), 1u);
  const Transition& enter = out.transitions_this_step[0];
  EXPECT_EQ(enter.from, SupervisorState::FollowPath);
  EXPECT_EQ(enter.to, SupervisorState::Evade);
  EXPECT_NE(enter.detail.find("threat id=7"), std::string::npos) << enter.detail;
  EXPECT_NE(enter.detail.find("t_cpa 0.50 s"), std::string::npos) << enter.detail;
  EXPECT_NE(enter.detail.find("d_miss 0.30 m"), std::string::npos) << enter.detail;
  EXPECT_NE(enter.detail.find("candidate 0 of 8"), std::string::npos) << enter.detail;
  EXPECT_EQ(enter.reason, TransitionReason::ThreatAtRisk);
  EXPECT_STREQ(to_string(enter.reason), "threat_at_risk");
  EXPECT_EQ(enter.threat_id, 7);
  EXPECT_EQ(enter.candidate, 0);
  EXPECT_EQ(enter.candidates, 8);
  EXPECT_NE(enter.detail.find("(+0 deg)"), std::string::npos) << enter.detail;
  EXPECT_EQ(enter.candidate_angle_deg, 0.0);
  EXPECT_EQ(out.state, SupervisorState::Evade);
  EXPECT_FALSE(out.planned);
  ASSERT_TRUE(out.evasion_evaluated);
  EXPECT_EQ(out.evasion.chosen, 0);
  EXPECT_NEAR((out.evasion.direction_W - Vec3(0, 0, 1)).norm(), 0.0, 1e-12);
  // Command one period ahead on the 1 m/s^2 ramp: 0.2 m/s up.
  EXPECT_NEAR((out.command.v_B - Vec3(0, 0, 0.2)).norm(), 0.0, 1e-12);

  // Executing: the same threat (same id) does not re-plan; commands point along +z and
  // ramp 0.4, 0.6, 0.8, 1.0 m/s.
  for (int k = 1; k <= 4; ++k) {
    fly(s, out.command, dt);
    const double t = k * dt;
    out = sup.step(t, s, path, {}, {threat_at(t)}, rng);
    EXPECT_EQ(out.state, SupervisorState::Evade) << t;
    EXPECT_TRUE(out.transitions_this_step.empty()) << t;
    EXPECT_FALSE(out.evasion_evaluated) << t;
    EXPECT_FALSE(out.planned) << t;
    // Level vehicle (omega = 0 throughout): body axes = world axes.
    EXPECT_NEAR(out.command.v_B.normalized().dot(sup.active_evasion().direction_W), 1.0, 1e-12) << t;
    EXPECT_NEAR(out.command.v_B.norm(), std::min(1.0, 0.2 * (k + 1)), 1e-12) << t;
    EXPECT_EQ(out.command.omega_B, Vec3::Zero());
  }
  EXPECT_NEAR(s.T_W_B.p_W.z(), 1.5 + 0.2 * (0.2 + 0.4 + 0.6 + 0.8), 1e-9);

  // t = 1.0 s: the manoeuvre is over; the threat has passed (t_cpa < 0): back to the DWA.
  fly(s, out.command, dt);
  out = sup.step(1.0, s, path, {}, {threat_at(1.0)}, rng);
  ASSERT_EQ(out.transitions_this_step.size(), 1u);
  EXPECT_EQ(out.transitions_this_step[0].from, SupervisorState::Evade);
  EXPECT_EQ(out.transitions_this_step[0].to, SupervisorState::FollowPath);
  EXPECT_EQ(out.transitions_this_step[0].detail, "evasion complete after 1.00 s");
  EXPECT_EQ(out.transitions_this_step[0].reason, TransitionReason::EvasionComplete);
  EXPECT_EQ(out.transitions_this_step[0].candidate, -1);
  EXPECT_DOUBLE_EQ(out.transitions_this_step[0].time_s, 1.0);
  EXPECT_EQ(out.state, SupervisorState::FollowPath);
  EXPECT_EQ(out.threats_at_risk, 0u);
  ASSERT_TRUE(out.planned);
  EXPECT_EQ(out.plan.status, PlanStatus::Ok);
  EXPECT_EQ(out.command.v_B, out.plan.command.v_B);
  for (int k = 6; k < 12; ++k) {
    fly(s, out.command, dt);
    out = sup.step(k * dt, s, path, {}, {threat_at(k * dt)}, rng);
    EXPECT_EQ(out.state, SupervisorState::FollowPath);
    EXPECT_TRUE(out.transitions_this_step.empty());
    EXPECT_TRUE(out.planned);
  }
}

TEST(Supervisor, AbortedEvasionBrakesAndStaysInFollowPath) {
  const VehicleModel v = test::omnicopter();
  Supervisor sup(v, small_planner(), test::paper_evasion(), test::paper_supervisor());
  const GlobalPath path = straight(0, 10);
  VehicleState s;
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  s.twist_B.v_B = Vec3(0.5, 0, 0);
  // A shell of static points (radius 0.7 m) around the vehicle blocks every manoeuvre
  // (see Evasion.AllCandidatesBlockedAborts). Threat: r = (3, -0.2, 0), v_rel = (-3.5, 0, 0):
  // t_cpa = 10.5/12.25 = 0.857 s, d_miss 0.2 m: risk.
  KdTreeMap shell(sphere_shell(s.T_W_B.p_W, 0.7, 4000));
  Obstacles obs;
  obs.static_map = &shell;
  Rng rng(5);
  const auto out = sup.step(0.0, s, path, obs, {threat(Vec3(3, -0.2, 1.5), Vec3(-3, 0, 0), 0.0, 4)}, rng);
  ASSERT_TRUE(out.evasion_evaluated);
  EXPECT_EQ(out.evasion.status, EvasionPlan::Status::Aborted);
  ASSERT_EQ(out.transitions_this_step.size(), 1u);
  const auto& tr = out.transitions_this_step[0];
  EXPECT_EQ(tr.from, SupervisorState::FollowPath);
  EXPECT_EQ(tr.to, SupervisorState::FollowPath);
  EXPECT_EQ(tr.detail.rfind("evasion aborted: all 8 candidates blocked", 0), 0u) << tr.detail;
  EXPECT_NE(tr.detail.find("threat id=4"), std::string::npos) << tr.detail;
  EXPECT_EQ(tr.reason, TransitionReason::EvasionAborted);
  EXPECT_EQ(tr.threat_id, 4);
  EXPECT_EQ(tr.candidates, 8);
  EXPECT_EQ(tr.candidate, -1);
  EXPECT_EQ(out.state, SupervisorState::FollowPath);
  EXPECT_FALSE(out.planned);
  // The emergency brake (planner.emergency_brake, default stop): the zero twist.
  EXPECT_EQ(out.command.v_B, Vec3::Zero());
  EXPECT_EQ(out.command.omega_B, Vec3::Zero());
  // With the paper's dynamic-window brake: vx in [0.5 - 1 * 0.2, 0.5 + 0.2] closest to 0 = 0.3.
  PlannerConfig window = small_planner();
  window.emergency_brake = EmergencyBrake::Window;
  Supervisor sup_w(v, window, test::paper_evasion(), test::paper_supervisor());
  Rng rng_w(5);
  const auto out_w = sup_w.step(0.0, s, path, obs, {threat(Vec3(3, -0.2, 1.5), Vec3(-3, 0, 0), 0.0, 4)}, rng_w);
  const Twist brake = compute_dynamic_window(s.twist_B, v.limits, 0.2).closest_to_zero();
  EXPECT_EQ(out_w.command.v_B, brake.v_B);
  EXPECT_EQ(out_w.command.omega_B, brake.omega_B);
  EXPECT_NEAR(out_w.command.v_B.x(), 0.3, 1e-12);
}

TEST(Supervisor, AnotherThreatDuringEvasionReplans) {
  Supervisor sup(test::omnicopter(), small_planner(), test::paper_evasion(), test::paper_supervisor());
  const GlobalPath path = straight(0, 10);
  VehicleState s;
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  Rng rng(1);
  const ThreatMessage a = threat(Vec3(0.3, 2.0, 1.5), Vec3(0, -4, 0), 0.0, 1);
  auto out = sup.step(0.0, s, path, {}, {a}, rng);
  ASSERT_EQ(out.state, SupervisorState::Evade);
  fly(s, out.command, 0.2);
  // A second threat (id 2) from +x, head-on along x at the vehicle's height.
  const ThreatMessage a2 = threat(Vec3(0.3, 2.0 - 0.8, 1.5), Vec3(0, -4, 0), 0.2, 1);
  const ThreatMessage b = threat(s.T_W_B.p_W + Vec3(3, 0.1, 0), Vec3(-4, 0, 0), 0.2, 2);
  out = sup.step(0.2, s, path, {}, {a2, b}, rng);
  ASSERT_EQ(out.transitions_this_step.size(), 1u);
  EXPECT_EQ(out.transitions_this_step[0].from, SupervisorState::Evade);
  EXPECT_EQ(out.transitions_this_step[0].to, SupervisorState::Evade);
  EXPECT_NE(out.transitions_this_step[0].detail.find("new threat id=2"), std::string::npos)
      << out.transitions_this_step[0].detail;
  EXPECT_EQ(out.transitions_this_step[0].reason, TransitionReason::NewThreat);
  EXPECT_EQ(out.transitions_this_step[0].threat_id, 2);
  EXPECT_EQ(out.transitions_this_step[0].candidate, sup.active_evasion().chosen);
  EXPECT_EQ(out.threat_index, 1);
  EXPECT_EQ(sup.active_evasion().threat_id, 2);
  EXPECT_DOUBLE_EQ(sup.active_evasion().start_time_s, 0.2);
}

TEST(Supervisor, GoalReachedAndLeavingIt) {
  Supervisor sup(test::omnicopter(), small_planner(), test::paper_evasion(), test::paper_supervisor());
  const GlobalPath path = straight(0, 1);
  VehicleState s;
  s.T_W_B.p_W = Vec3(1, 0, 1.5);  // on the last waypoint
  Rng rng(2);
  auto out = sup.step(0.0, s, path, {}, {}, rng);
  ASSERT_EQ(out.transitions_this_step.size(), 1u);
  EXPECT_EQ(out.transitions_this_step[0].to, SupervisorState::GoalReached);
  EXPECT_EQ(out.transitions_this_step[0].detail.rfind("goal reached: progress 1.00 m of 1.00 m", 0), 0u)
      << out.transitions_this_step[0].detail;
  EXPECT_EQ(out.transitions_this_step[0].reason, TransitionReason::GoalReached);
  EXPECT_EQ(out.state, SupervisorState::GoalReached);
  out = sup.step(0.2, s, path, {}, {}, rng);
  EXPECT_TRUE(out.transitions_this_step.empty());
  EXPECT_EQ(out.state, SupervisorState::GoalReached);
  // Pushed out of the goal tolerance: back to path following.
  s.T_W_B.p_W = Vec3(0.5, 0.5, 1.5);
  out = sup.step(0.4, s, path, {}, {}, rng);
  ASSERT_EQ(out.transitions_this_step.size(), 1u);
  EXPECT_EQ(out.transitions_this_step[0].from, SupervisorState::GoalReached);
  EXPECT_EQ(out.transitions_this_step[0].to, SupervisorState::FollowPath);
  EXPECT_NE(out.transitions_this_step[0].detail.find("left the goal tolerance"), std::string::npos);
  EXPECT_EQ(out.transitions_this_step[0].reason, TransitionReason::LeftGoal);
}

TEST(Supervisor, StallsWithoutProgressUntilANewPath) {
  SupervisorParams sp;
  sp.stall_time_s = 1.0;
  const VehicleModel v = test::omnicopter();
  Supervisor sup(v, small_planner(), test::paper_evasion(), sp);
  const GlobalPath path = straight(0, 10);
  VehicleState s;  // held in place: the commands are not applied
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  Rng rng(4);
  SupervisorOutput out;
  for (int k = 0; k < 5; ++k) {
    sup.step(0.2 * k, s, path, {}, {}, rng, out);
    EXPECT_EQ(out.state, SupervisorState::FollowPath) << k;
  }
  // t = 1.0 s: progress grew 0 m in 1.0 s (< 0.1 m).
  sup.step(1.0, s, path, {}, {}, rng, out);
  ASSERT_EQ(out.transitions_this_step.size(), 1u);
  EXPECT_EQ(out.transitions_this_step[0].to, SupervisorState::Stalled);
  const Transition& st = out.transitions_this_step[0];
  EXPECT_EQ(st.detail.rfind("stalled: progress grew 0.000 m in 1.0 s (needs 0.100 m); blocked by ", 0), 0u) << st.detail;
  EXPECT_EQ(st.reason, TransitionReason::Stalled);
  // What blocked it: nothing in the way (no obstacles), six DWA cycles (t = 0 ... 1.0) summed.
  ASSERT_TRUE(st.has_blockage);
  EXPECT_EQ(st.blockage.blocked_by, BlockedBy::None);
  EXPECT_EQ(st.blockage.cycles, 6u);
  EXPECT_GT(st.blockage.feasible, 0u);
  EXPECT_EQ(st.blockage.rejected_static + st.blockage.rejected_unknown, 0u);
  EXPECT_EQ(st.blockage.p_W, s.T_W_B.p_W);
  EXPECT_EQ(out.command.v_B, compute_dynamic_window(s.twist_B, v.limits, 0.2).closest_to_zero().v_B);
  sup.step(1.2, s, path, {}, {}, rng, out);
  EXPECT_EQ(out.state, SupervisorState::Stalled);
  EXPECT_FALSE(out.planned);
  const GlobalPath other = straight(0, 5);
  sup.step(1.4, s, other, {}, {}, rng, out);
  ASSERT_EQ(out.transitions_this_step.size(), 1u);
  EXPECT_EQ(out.transitions_this_step[0].detail, "new path");
  EXPECT_EQ(out.transitions_this_step[0].reason, TransitionReason::NewPath);
  EXPECT_EQ(out.state, SupervisorState::FollowPath);
  EXPECT_TRUE(out.planned);
}

TEST(Supervisor, InvalidInputAndInvalidThreats) {
  Supervisor sup(test::omnicopter(), small_planner(), test::paper_evasion(), test::paper_supervisor());
  const GlobalPath path = straight(0, 10);
  VehicleState s;
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  Rng rng(6);
  auto out = sup.step(std::nan(""), s, path, {}, {}, rng);
  EXPECT_FALSE(out.message.empty());
  EXPECT_EQ(out.command.v_B, Vec3::Zero());
  EXPECT_TRUE(out.transitions_this_step.empty());
  // A non-finite threat is counted and skipped; a far one is not at risk: the DWA runs.
  ThreatMessage bad = threat(Vec3(1, 0, 1.5), Vec3(-1, 0, 0), 0.0, 1);
  bad.p_W.y() = INFINITY;
  const ThreatMessage far = threat(Vec3(30, 0, 1.5), Vec3(-1, 0, 0), 0.0, 2);
  out = sup.step(0.0, s, path, {}, {bad, far}, rng);
  EXPECT_EQ(out.threats_invalid, 1u);
  EXPECT_EQ(out.threats_at_risk, 0u);
  EXPECT_EQ(out.state, SupervisorState::FollowPath);
  EXPECT_TRUE(out.planned);
  SupervisorParams sp;
  sp.stall_time_s = 0.0;
  Supervisor broken(test::omnicopter(), small_planner(), test::paper_evasion(), sp);
  ASSERT_FALSE(broken.problems().empty());
  EXPECT_NE(broken.problems()[0].find("supervisor.stall_time_s must be in (0, 1e+05], got 0"), std::string::npos);
  out = broken.step(0.0, s, path, {}, {}, rng);
  EXPECT_FALSE(out.message.empty());
  EXPECT_FALSE(out.planned);
}
}  // namespace OMNIDWA_UNITY_ID
