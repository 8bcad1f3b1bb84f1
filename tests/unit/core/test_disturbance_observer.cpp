// Issue 15: disturbance compensation (disturbance_observer.hpp) and how the AutonomyStack
// sends the planned command minus the estimated offset.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "omnidwa/autonomy_stack.hpp"
#include "omnidwa/disturbance_observer.hpp"
#include "omnidwa/obstacle_map.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa/state_prediction.hpp"
#include "omnidwa_test_support.hpp"
#include "omnidwa_test_vehicle.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt).
namespace OMNIDWA_UNITY_ID {
namespace {

constexpr double kTau = 1.0 / 7.0;

// The observer's model, exactly: v' = (c - v) / tau + a_d per axis over dt.
Vec3 first_order(const Vec3& v, const Vec3& c, const Vec3& a_d, double dt) {
  const Vec3 target = c + a_d * kTau;
  return target + (v - target) * std::exp(-dt / kTau);
}

VehicleState at(const Vec3& p, const Vec3& v_B, const Quat& q = Quat::Identity()) {
  VehicleState s;
  s.T_W_B.p_W = p;
  s.T_W_B.q_W_B = q;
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

TEST(DisturbanceObserver, AConstantPushIsEstimatedExactlyWhateverTheCommands) {
  // A first-order vehicle (the observer's model) under a constant push, with a new command
  // every 0.2 s and a latency of 0.07 s (each interval has two commands): the raw estimate is
  // a_d tau exactly, from the second message on.
  DisturbanceParams p;
  p.compensation = true;  // opt-in (off by default)
  p.filter_gain = 1.0;
  DisturbanceObserver obs(p);
  CommandHistory sent;
  const double L = 0.07, dt = 0.2;
  const Vec3 a_d(0.3, -1.0, 0.2);
  const Quat q(Eigen::AngleAxisd(0.7, Vec3::UnitZ()));  // a turned body: the push is in W
  const Vec3 a_d_B = q.conjugate() * a_d;
  std::mt19937_64 rng(3);
  Vec3 v = Vec3::Zero();
  sent.push(-1.0, Twist{});  // hovering before the start
  for (int k = 0; k < 10; ++k) {
    const double t = k * dt;
    obs.update(t, at(Vec3::Zero(), v, q), sent, L);
    if (k >= 1) {
      EXPECT_NEAR((obs.offset_W() - a_d * kTau).norm(), 0.0, 1e-12) << "k " << k;
    }
    // Fly the interval: the previous command until t + L, then the new one.
    const Vec3 c_old = sent.command(sent.size() - 1).v_B;
    Twist c;
    c.v_B = test::random_vec(rng, -0.5, 0.5);
    sent.push(t, c);
    v = first_order(first_order(v, c_old, a_d_B, L), c.v_B, a_d_B, dt - L);
  }
  // The compensation: the excess over the dead band (no noise: the fixed part), in W.
  const double n = (a_d * kTau).norm();
  EXPECT_NEAR(obs.deadband_mps(), p.deadband_mps, 1e-12);
  EXPECT_NEAR((obs.compensation_W() - a_d * kTau * ((n - p.deadband_mps) / n)).norm(), 0.0, 1e-12);
  Twist planned;
  planned.v_B = Vec3(0.2, 0.1, 0.0);
  planned.omega_B = Vec3(0.1, 0.2, 0.3);
  const Twist out = obs.compensate(planned, q, Limits{});
  EXPECT_NEAR((out.v_B - (planned.v_B - q.conjugate() * obs.compensation_W())).norm(), 0.0, 1e-12);
  EXPECT_EQ(out.omega_B, planned.omega_B);
}

TEST(DisturbanceObserver, NoPushNoCompensationAndRepeatedOrStaleMessagesAddNothing) {
  DisturbanceObserver obs;
  CommandHistory sent;
  sent.push(-1.0, Twist{});
  Vec3 v = Vec3::Zero();
  for (int k = 0; k < 10; ++k) {
    const double t = 0.2 * k;
    obs.update(t, at(Vec3::Zero(), v), sent, 0.0);
    Twist c;
    c.v_B = Vec3(0.1 * k, 0.0, 0.0);
    sent.push(t, c);
    v = first_order(v, c.v_B, Vec3::Zero(), 0.2);
  }
  EXPECT_LT(obs.offset_W().norm(), 1e-12);
  Twist planned;
  planned.v_B = Vec3(0.3, -0.2, 0.1);
  const Twist out = obs.compensate(planned, Quat::Identity(), Limits{});
  EXPECT_TRUE(test::same_bits(out.v_B.x(), planned.v_B.x()) && test::same_bits(out.v_B.y(), planned.v_B.y()) &&
              test::same_bits(out.v_B.z(), planned.v_B.z()));
  // The same stamp again (a dropout repeats the last message) with a wrong velocity: ignored.
  obs.update(1.8, at(Vec3::Zero(), Vec3(5, 5, 5)), sent, 0.0);
  EXPECT_LT(obs.offset_W().norm(), 1e-12);
  // A gap beyond max_gap_s restarts: the next message gives nothing yet.
  obs.update(10.0, at(Vec3::Zero(), Vec3(5, 5, 5)), sent, 0.0);
  EXPECT_EQ(obs.offset_W(), Vec3::Zero());
  // Non-finite odometry: reset, no throw.
  obs.update(10.2, at(Vec3::Zero(), Vec3(std::nan(""), 0, 0)), sent, 0.0);
  EXPECT_EQ(obs.compensation_W(), Vec3::Zero());
}

// The wind margin: margin_s x the largest compensation of the last margin_memory_s, capped; a
// smaller compensation later does not lower it until the peak expires; none without a push.
TEST(DisturbanceObserver, WindMarginRemembersThePeakCompensationForItsMemory) {
  DisturbanceParams p;
  p.filter_gain = 1.0;
  p.margin_s = 1.0;
  p.margin_max_m = 0.1;
  p.margin_memory_s = 5.0;
  DisturbanceObserver obs(p);
  CommandHistory sent;
  sent.push(-1.0, Twist{});
  Vec3 v = Vec3::Zero();
  // A push that leaves a_d tau = 0.07 m/s, then one of a third of it, then none.
  auto push_at = [](double t) { return t < 1.0 ? Vec3(0.49, 0, 0) : t < 3.0 ? Vec3(0.49 / 3.0, 0, 0) : Vec3::Zero(); };
  double peak = 0.0, peak_t = 0.0;
  for (int k = 0; k <= 60; ++k) {
    const double t = 0.2 * k;
    obs.update(t, at(Vec3::Zero(), v), sent, 0.0);
    const double c = obs.compensation_W().norm();
    if (c > 0.0 && (c >= peak || t - peak_t > p.margin_memory_s)) peak = c, peak_t = t;
    const double want = t - peak_t <= p.margin_memory_s ? std::min(p.margin_max_m, p.margin_s * peak) : 0.0;
    EXPECT_NEAR(obs.margin_m(t), want, 1e-15) << "t " << t;
    if (t > 3.0 && t < 5.5) EXPECT_GT(obs.margin_m(t), 0.04);  // the first push, remembered after it ended
    sent.push(t, Twist{});
    v = first_order(v, Vec3::Zero(), push_at(t), 0.2);
  }
  EXPECT_NEAR(peak, 0.07 - p.deadband_mps, 1e-9);                   // the first push's excess
  EXPECT_EQ(obs.margin_m(12.0), 0.0);                                // expired: no push since 3 s
  p.margin_max_m = 0.02;  // the cap
  DisturbanceObserver capped(p);
  CommandHistory sent2;
  sent2.push(-1.0, Twist{});
  v = Vec3::Zero();
  for (int k = 0; k <= 5; ++k) {
    capped.update(0.2 * k, at(Vec3::Zero(), v), sent2, 0.0);
    sent2.push(0.2 * k, Twist{});
    v = first_order(v, Vec3::Zero(), push_at(0.0), 0.2);
  }
  EXPECT_EQ(capped.margin_m(1.0), 0.02);
  p.compensation = false;  // no compensation: no margin
  DisturbanceObserver off(p);
  off.update(0.0, at(Vec3::Zero(), Vec3::Zero()), sent, 0.0);
  EXPECT_EQ(off.margin_m(0.0), 0.0);
}

// The planner with an extra inflation: eq. 1 uses the vehicle's inflation plus the margin, and
// a margin of 0 gives the same result bit for bit as never setting it.
TEST(DisturbanceObserver, PlannerExtraInflationWidensEquationOne) {
  const VehicleModel v = test::omnicopter();
  PlannerConfig c;
  c.sampler.samples = 300;
  Planner a(v, c), b(v, c);
  const GlobalPath path = test::straight_path(0.0, 6.0);
  std::vector<Vec3> pole;  // a vertical pole beside the path, 0.62 m to its side at x = 1
  for (int k = 0; k <= 40; ++k) pole.push_back(Vec3(1.0, 0.62, 0.5 + 0.05 * k));
  KdTreeMap wall(pole);
  Obstacles obs;
  obs.static_map = &wall;
  VehicleState s = at(Vec3(0, 0, 1.5), Vec3(0.5, 0, 0));
  Rng r1(5), r2(5);
  b.set_extra_inflation(0.0);
  const PlanResult ra = a.plan(s, path, obs, r1), rb = b.plan(s, path, obs, r2);
  EXPECT_EQ(ra.best_index, rb.best_index);
  EXPECT_TRUE(test::same_bits(ra.best_total, rb.best_total));
  EXPECT_EQ(ra.effective_inflation_m, v.inflation_m);
  CollisionChecker bare(v, c.collision);
  double closest = INFINITY;  // without the margin the chosen rollout passes the pole closer than 0.35 m
  for (const Pose& pose : ra.best_rollout) closest = std::min(closest, bare.bare_clearance(pose, wall));
  ASSERT_LT(closest, v.inflation_m + 0.3);
  b.set_extra_inflation(0.3);
  EXPECT_EQ(b.extra_inflation(), 0.3);
  Rng r3(5);
  const PlanResult rc = b.plan(s, path, obs, r3);
  EXPECT_DOUBLE_EQ(rc.effective_inflation_m, v.inflation_m + 0.3);
  // The chosen rollout keeps the wider margin from the pole (bare spheres).
  for (const Pose& pose : rc.best_rollout) EXPECT_GT(bare.bare_clearance(pose, wall), v.inflation_m + 0.3);
  b.set_extra_inflation(-1.0);  // negative or non-finite: none
  EXPECT_EQ(b.extra_inflation(), 0.0);
  b.set_extra_inflation(std::nan(""));
  EXPECT_EQ(b.extra_inflation(), 0.0);
}

TEST(DisturbanceObserver, NoisyOdometryWidensTheDeadBandInsteadOfReachingTheCommand) {
  // Velocity noise of 0.05 m/s per axis (the odometry-noise fault) and no push: with the dead
  // band's fixed part alone most cycles would send noise; the measured noise keeps them quiet.
  for (double factor : {0.0, 3.0}) {
    DisturbanceParams p;
    p.compensation = true;  // opt-in (off by default)
    p.noise_factor = factor;
    DisturbanceObserver obs(p);
    CommandHistory sent;
    sent.push(-1.0, Twist{});
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0.0, 0.05);
    Vec3 v = Vec3::Zero();
    int compensated = 0;
    const int n = 500;
    for (int k = 0; k < n; ++k) {
      const double t = 0.2 * k;
      const Vec3 measured = v + Vec3(noise(rng), noise(rng), noise(rng));
      obs.update(t, at(Vec3::Zero(), measured), sent, 0.0);
      if (k >= 20 && !obs.compensation_W().isZero(0.0)) ++compensated;
      Twist c;
      c.v_B = Vec3(0.5 * std::sin(0.1 * k), 0.0, 0.0);
      sent.push(t, c);
      v = first_order(v, c.v_B, Vec3::Zero(), 0.2);
    }
    SCOPED_TRACE(factor);
    if (factor == 0.0)
      EXPECT_GT(compensated, n / 2);
    else
      EXPECT_LT(compensated, n / 50);
  }
}

TEST(DisturbanceObserver, ARangeProblemIsNamed) {
  StatePredictionParams p;
  p.disturbance.filter_gain = 0.0;
  p.disturbance.tracking_time_constant_s = -1.0;
  const auto e = p.validate();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NE(e[0].find("robustness.disturbance.tracking_time_constant_s"), std::string::npos) << e[0];
  EXPECT_NE(e[1].find("robustness.disturbance.filter_gain"), std::string::npos) << e[1];
}

TEST(DisturbanceObserver, TheStackFliesThePlannedVelocityUnderAPush) {
  // A first-order vehicle pushed sideways (1 m/s^2 along +y: a 3 N gust on 3 kg) along a
  // straight path, closed loop with the stack for 6 s of simulated time. With compensation the
  // vehicle flies the velocity the planner planned (to within the dead band); without it (the
  // paper) it flies 1/7 m/s off it every cycle, and the command sent is the planned one.
  const Vec3 a_d(0.0, 1.0, 0.0);
  double final_error[2] = {0.0, 0.0};
  for (int on = 0; on < 2; ++on) {
    AutonomyStackConfig cfg = small_config();
    cfg.prediction.disturbance.compensation = on == 1;
    AutonomyStack stack(cfg, far_wall(), LocalMapParams{}, 1);
    stack.set_path(test::straight_path(0, 20));
    Pose T{Vec3(0, 0, 1.5), Quat::Identity()};
    Vec3 v = Vec3::Zero();
    const double dt = 0.2;
    for (int k = 0; k < 30; ++k) {
      const CycleRecord& r = stack.plan(k * dt, at(T.p_W, v));
      ASSERT_TRUE(r.out.planned);
      const Twist planned = r.out.plan.command, sent = r.out.command;
      if (on == 0) {
        EXPECT_EQ(sent.v_B, planned.v_B);
        EXPECT_FALSE(r.disturbance_W.has_value());
      } else {
        ASSERT_TRUE(r.disturbance_W.has_value());
      }
      // 20 small steps of the first-order loop (body = world: the attitude is held level)
      for (int j = 0; j < 20; ++j) {
        v = first_order(v, sent.v_B, a_d, dt / 20);
        T.p_W += v * (dt / 20);
      }
      if (k == 29) final_error[on] = (v - planned.v_B).norm();
    }
  }
  EXPECT_NEAR(final_error[0], 1.0 * kTau, 0.02);  // the paper: the whole offset
  EXPECT_LT(final_error[1], 0.03);                // compensated: within the dead band
}

}  // namespace OMNIDWA_UNITY_ID
