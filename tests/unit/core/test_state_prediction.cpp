// Issue 15: latency compensation and the odometry watchdog (state_prediction.hpp) and how the
// AutonomyStack uses them.
#include <gtest/gtest.h>

#include <cmath>

#include "omnidwa/autonomy_stack.hpp"
#include "omnidwa_test_support.hpp"
#include "omnidwa_test_vehicle.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

VehicleState moving(const Vec3& p, const Vec3& v_B) {
  VehicleState s;
  s.T_W_B.p_W = p;
  s.twist_B.v_B = v_B;
  return s;
}

AutonomyStackConfig small_config() {
  AutonomyStackConfig c;
  c.vehicle = test::omnicopter();
  c.planner.sampler.samples = 200;
  c.unknown = test::ttl_memory();
  c.evasion = test::paper_evasion();
  c.supervisor = test::paper_supervisor();
  return c;
}

std::vector<Vec3> far_wall() { return {Vec3(50, 50, 0), Vec3(50, 51, 0), Vec3(51, 50, 0)}; }

}  // namespace

TEST(StatePrediction, WithoutCommandsInFlightTheMeasuredTwistIsHeld) {
  CommandHistory h;
  Twist xi;
  xi.v_B = Vec3(1.0, 0.0, 0.0);
  xi.omega_B = Vec3(0.0, 0.0, 0.5);
  VehicleState s;
  s.T_W_B.p_W = Vec3(1, 2, 3);
  s.twist_B = xi;
  const VehicleState p = predict_state(s, 0.0, 0.4, h, 0.4);
  const Pose expect = integrate_twist(s.T_W_B, xi, 0.4);
  EXPECT_NEAR((p.T_W_B.p_W - expect.p_W).norm(), 0.0, 1e-12);
  EXPECT_NEAR(p.T_W_B.q_W_B.angularDistance(expect.q_W_B), 0.0, 1e-12);
  // No time to cover (or a target in the past): the odometry itself.
  const VehicleState same = predict_state(s, 0.4, 0.4, h, 0.4);
  EXPECT_EQ(same.T_W_B.p_W, s.T_W_B.p_W);
  EXPECT_EQ(same.twist_B.v_B, s.twist_B.v_B);
}

TEST(StatePrediction, CommandsInFlightTakeOverAtTheirEffectTimes) {
  // Latency 0.4 s. Commands at t = 0.0 (vx 1, effect 0.4 = the odometry's time), 0.2 (vx 2,
  // effect 0.6) and 0.4 (vx 0, effect 0.8). Odometry at 0.4 with vx 1.
  CommandHistory h;
  auto vx = [](double v) {
    Twist t;
    t.v_B.x() = v;
    return t;
  };
  h.push(0.0, vx(1.0));
  h.push(0.2, vx(2.0));
  h.push(0.4, vx(0.0));
  const VehicleState p = predict_state(moving(Vec3::Zero(), Vec3(1, 0, 0)), 0.4, 0.8, h, 0.4);
  // 0.4..0.6 at 1 m/s, 0.6..0.8 at 2 m/s: 0.6 m; the command at 0.4 takes effect at 0.8.
  EXPECT_NEAR(p.T_W_B.p_W.x(), 0.6, 1e-12);
  EXPECT_NEAR(p.twist_B.v_B.x(), 0.0, 1e-15);  // the last command issued, in effect at 0.8
  // Predicting only to 0.7 stops in the middle of the second segment.
  const VehicleState q = predict_state(moving(Vec3::Zero(), Vec3(1, 0, 0)), 0.4, 0.7, h, 0.4);
  EXPECT_NEAR(q.T_W_B.p_W.x(), 0.2 + 0.2, 1e-12);
  EXPECT_NEAR(q.twist_B.v_B.x(), 2.0, 1e-15);
}

TEST(StatePrediction, HistoryIsARingOfFixedCapacity) {
  CommandHistory h;
  for (std::size_t i = 0; i < CommandHistory::kCapacity + 10; ++i) h.push(static_cast<double>(i), Twist{});
  ASSERT_EQ(h.size(), CommandHistory::kCapacity);
  EXPECT_EQ(h.time_s(0), 10.0);
  EXPECT_EQ(h.time_s(h.size() - 1), static_cast<double>(CommandHistory::kCapacity + 9));
}

TEST(StatePrediction, ParamsAreValidated) {
  StatePredictionParams p;
  EXPECT_TRUE(p.validate().empty());
  p.latency_s = -1.0;
  p.odometry_timeout_s = 0.0;
  const auto e = p.validate();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NE(e[0].find("robustness.odometry_timeout_s"), std::string::npos) << e[0];
  EXPECT_NE(e[1].find("robustness.latency_s"), std::string::npos) << e[1];
  EXPECT_STREQ(to_string(OdometryLoss::Brake), "brake");
}

TEST(StatePrediction, StackPlansFromThePredictedStateWithAKnownLatency) {
  // Two stacks, one compensating 0.4 s, one the paper: the compensating one plans from the
  // odometry carried forward by its own commands in flight.
  AutonomyStackConfig cfg = small_config();
  cfg.prediction.latency_s = 0.4;
  AutonomyStack comp(cfg, far_wall(), LocalMapParams{}, 1);
  cfg.prediction.latency_compensation = false;
  AutonomyStack paper(cfg, far_wall(), LocalMapParams{}, 1);
  comp.set_path(test::straight_path(0, 10));
  paper.set_path(test::straight_path(0, 10));
  const VehicleState s = moving(Vec3(0, 0, 1.5), Vec3(0.5, 0, 0));
  const CycleRecord& c0 = comp.plan(0.0, s);
  ASSERT_TRUE(c0.out.planned);
  // First cycle: no commands in flight, the measured 0.5 m/s for 0.4 s.
  EXPECT_NEAR(comp.planned_state().T_W_B.p_W.x(), 0.2, 1e-12);
  EXPECT_EQ(c0.state.T_W_B.p_W, s.T_W_B.p_W);  // the record keeps the measured odometry
  const Twist first = c0.out.command;
  (void)paper.plan(0.0, s);
  EXPECT_EQ(paper.planned_state().T_W_B.p_W, s.T_W_B.p_W);
  // Second cycle 0.2 s later: 0.2 s of the measured twist, then 0.2 s of the first command.
  const CycleRecord& c1 = comp.plan(0.2, s);
  ASSERT_TRUE(c1.out.planned);
  const Pose expect = integrate_twist(integrate_twist(s.T_W_B, s.twist_B, 0.2), first, 0.2);
  EXPECT_NEAR((comp.planned_state().T_W_B.p_W - expect.p_W).norm(), 0.0, 1e-12);
  EXPECT_EQ(comp.planned_state().twist_B.v_B, first.v_B);
}

TEST(StatePrediction, ZeroLatencyAndFreshOdometryChangeNothing) {
  AutonomyStackConfig cfg = small_config();
  AutonomyStack a(cfg, far_wall(), LocalMapParams{}, 5);
  cfg.prediction.latency_compensation = false;
  AutonomyStack b(cfg, far_wall(), LocalMapParams{}, 5);
  a.set_path(test::straight_path(0, 10));
  b.set_path(test::straight_path(0, 10));
  VehicleState s = moving(Vec3(0, 0, 1.5), Vec3::Zero());
  for (int k = 0; k < 4; ++k) {
    const double t = 0.2 * k;
    const Twist ca = a.plan(t, s, t).out.command;
    const Twist cb = b.plan(t, s).out.command;
    ASSERT_EQ(ca.v_B, cb.v_B) << k;
    ASSERT_EQ(ca.omega_B, cb.omega_B) << k;
    s.T_W_B = integrate_twist(s.T_W_B, ca, 0.2);
    s.twist_B = ca;
  }
}

TEST(StatePrediction, LostOdometryBrakesOrContinues) {
  AutonomyStackConfig cfg = small_config();
  cfg.prediction.odometry_timeout_s = 0.3;
  AutonomyStack brake(cfg, far_wall(), LocalMapParams{}, 1);
  cfg.prediction.odometry_loss = OdometryLoss::Continue;
  AutonomyStack go_on(cfg, far_wall(), LocalMapParams{}, 1);
  for (AutonomyStack* st : {&brake, &go_on}) st->set_path(test::straight_path(0, 10));
  const VehicleState s = moving(Vec3(0, 0, 1.5), Vec3(0.5, 0, 0));
  ASSERT_TRUE(brake.plan(0.0, s, 0.0).out.planned);
  // 0.2 s old: still fresh enough; planned from the state dead-reckoned over the gap.
  const CycleRecord& fresh = brake.plan(0.2, s, 0.0);
  EXPECT_TRUE(fresh.out.planned);
  EXPECT_FALSE(brake.odometry_lost());
  EXPECT_GT(brake.planned_state().T_W_B.p_W.x(), 0.0);
  // 0.4 s old: lost. Brake: the zero twist, no planning, the reason in the message.
  const CycleRecord& lost = brake.plan(0.4, s, 0.0);
  EXPECT_TRUE(brake.odometry_lost());
  EXPECT_FALSE(lost.out.planned);
  EXPECT_EQ(lost.out.command.v_B, Vec3::Zero());
  EXPECT_EQ(lost.out.command.omega_B, Vec3::Zero());
  EXPECT_NE(lost.out.message.find("odometry lost"), std::string::npos) << lost.out.message;
  EXPECT_EQ(lost.out.state, SupervisorState::FollowPath);  // the supervisor's state is kept
  // A stamp in the future or NaN counts as lost too.
  EXPECT_FALSE(brake.plan(0.6, s, 0.9).out.planned);
  EXPECT_FALSE(brake.plan(0.8, s, std::nan("")).out.planned);
  // Odometry back: planning resumes.
  EXPECT_TRUE(brake.plan(1.0, s, 1.0).out.planned);
  EXPECT_FALSE(brake.odometry_lost());
  // Continue (the paper): plans from the stale odometry as if it were current.
  (void)go_on.plan(0.0, s, 0.0);
  const CycleRecord& c = go_on.plan(0.4, s, 0.0);
  EXPECT_TRUE(go_on.odometry_lost());
  EXPECT_TRUE(c.out.planned);
  EXPECT_NE(c.out.command.v_B, Vec3::Zero());
}
}  // namespace OMNIDWA_UNITY_ID
