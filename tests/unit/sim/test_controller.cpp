#include <gtest/gtest.h>

#include <cmath>

#include "omnidwa/sim/controller.hpp"
#include "omnidwa/sim/vehicle_sim.hpp"

namespace omnidwa::sim {
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

struct StepMetrics {
  double t90_s = -1.0;    // first time the response reaches 90 % of the step
  double rise_s = -1.0;   // 10 % -> 90 %
  double overshoot = 0.0; // (peak - target) / target
  double final = 0.0;
  double max_cross = 0.0; // largest |twist| on the other five axes
};

// Step of `target` on twist axis `axis` (0..5: vx..wz) from trimmed hover at q.
StepMetrics step_response(ActuatorKind kind, int axis, double target, const Quat& q, double T_s) {
  VehicleSimParams p = VehicleSimParams::omnicopter_default();
  p.kind = kind;
  VehicleSimulator sim(p);
  RigidBodyState s;
  s.T_W_B.q_W_B = q;
  sim.reset(s);
  std::array<double, 6> c{};
  c[static_cast<std::size_t>(axis)] = target;
  sim.set_command(Twist::from_array(c));
  StepMetrics m;
  double t10 = -1.0, peak = 0.0;
  const int steps = static_cast<int>(std::lround(T_s * 1000.0));
  for (int i = 0; i < steps; ++i) {
    sim.advance(1e-3);
    const double y = sim.state().twist_B().to_array()[static_cast<std::size_t>(axis)];
    if (t10 < 0 && y >= 0.1 * target) t10 = sim.time_s();
    if (m.t90_s < 0 && y >= 0.9 * target) m.t90_s = sim.time_s();
    peak = std::max(peak, y);
    m.final = y;
    for (int j = 0; j < 6; ++j)
      if (j != axis)
        m.max_cross = std::max(m.max_cross, std::abs(sim.state().twist_B().to_array()[static_cast<std::size_t>(j)]));
  }
  m.rise_s = m.t90_s - t10;
  m.overshoot = (peak - target) / target;
  return m;
}

TEST(Controller, HoverHoldsAltitudeAtAnyAttitude) {
  // Trimmed start, zero command: |z| < 0.02 m for 5 s level, at 90 deg roll and upside down.
  for (const Quat& q : {Quat::Identity(), Quat(Eigen::AngleAxisd(0.5 * M_PI, Vec3::UnitX())),
                        Quat(Eigen::AngleAxisd(M_PI, Vec3::UnitX())),
                        Quat(Eigen::AngleAxisd(2.1, Vec3(1, -2, 0.5).normalized()))}) {
    VehicleSimulator sim(VehicleSimParams::omnicopter_default());
    RigidBodyState s;
    s.T_W_B.p_W = Vec3(1, 2, 3);
    s.T_W_B.q_W_B = q;
    sim.reset(s);
    double worst = 0.0;
    for (int i = 0; i < 50; ++i) {
      sim.advance(0.1);
      worst = std::max(worst, std::abs(sim.state().T_W_B.p_W.z() - 3.0));
      EXPECT_FALSE(sim.actuator_saturated());
    }
    EXPECT_NEAR(sim.time_s(), 5.0, 1e-12);
    EXPECT_LT(worst, 0.02);
    EXPECT_LT((sim.state().T_W_B.p_W - Vec3(1, 2, 3)).norm(), 0.02);
    EXPECT_LT(rotation_angle(sim.state().T_W_B.q_W_B, q), 1e-3);
  }
}

TEST(Controller, UntrimmedStartSagsBrieflyAndRecovers) {
  // From zero thrust the vehicle falls until the motors spin up (tau = 30 ms); the
  // velocity loop stops the fall within a few cm and the integrator brings it back.
  VehicleSimulator sim(VehicleSimParams::omnicopter_default());
  RigidBodyState s;
  s.T_W_B.q_W_B = Quat(Eigen::AngleAxisd(0.5 * M_PI, Vec3::UnitY()));
  sim.reset(s, false);
  double lowest = 0.0;
  for (int i = 0; i < 5000; ++i) {
    sim.advance(1e-3);
    lowest = std::min(lowest, sim.state().T_W_B.p_W.z());
  }
  EXPECT_LT(lowest, -0.005);
  EXPECT_GT(lowest, -0.06);
  EXPECT_LT(std::abs(sim.state().T_W_B.p_W.z()), std::abs(lowest));
  EXPECT_LT(sim.state().v_B.norm(), 0.01);
}

TEST(Controller, ForwardVelocityStep) {
  // 0.5 m/s forward: 90 % within 1.0 s, overshoot < 15 %; the designed rise time
  // (10-90 %) is 0.2-0.3 s, the tracking lag the planner (0.2 s period) lives with.
  const StepMetrics m = step_response(ActuatorKind::Rotors, 0, 0.5, Quat::Identity(), 3.0);
  EXPECT_GT(m.t90_s, 0.0);
  EXPECT_LT(m.t90_s, 1.0);
  EXPECT_LT(m.overshoot, 0.15);
  EXPECT_GT(m.rise_s, 0.15);
  EXPECT_LT(m.rise_s, 0.35);
  EXPECT_NEAR(m.final, 0.5, 0.02);
  EXPECT_LT(m.max_cross, 1e-6);  // level and not rotating: the axes are fully decoupled
}

TEST(Controller, YawRateStep) {
  const StepMetrics m = step_response(ActuatorKind::Rotors, 5, 0.5, Quat::Identity(), 3.0);
  EXPECT_GT(m.t90_s, 0.0);
  EXPECT_LT(m.t90_s, 1.0);
  EXPECT_LT(m.overshoot, 0.15);
  EXPECT_GT(m.rise_s, 0.15);
  EXPECT_LT(m.rise_s, 0.35);
  EXPECT_NEAR(m.final, 0.5, 0.02);
  // Yawing about the vertical keeps gravity fixed in B: no cross-coupling either.
  EXPECT_LT(m.max_cross, 1e-6);
}

TEST(Controller, StepsOnEveryAxisAtAnAwkwardAttitude) {
  // While the body rotates, gravity turns in B at |omega| g = 4.9 m/s^3, and its
  // compensation lags by the motor time constant plus the controller hold (~0.035 s), an
  // acceleration error of ~0.17 m/s^2, i.e. ~0.17 / Kp = 0.025 m/s of transient velocity
  // error on the linear axes (measured <= 0.03). Real, and left for the planner to absorb.
  const Quat q(Eigen::AngleAxisd(2.5, Vec3(0.3, 1.0, -0.4).normalized()));
  for (int axis = 0; axis < 6; ++axis) {
    const StepMetrics m = step_response(ActuatorKind::Rotors, axis, 0.5, q, 1.5);
    EXPECT_LT(m.t90_s, 1.0) << "axis " << axis;
    EXPECT_LT(m.overshoot, 0.15) << "axis " << axis;
    EXPECT_LT(m.max_cross, axis < 3 ? 1e-6 : 0.04) << "axis " << axis;
  }
}

TEST(Controller, BoxWrenchActuatorTracksToo) {
  const StepMetrics m = step_response(ActuatorKind::BoxWrench, 1, 0.5, Quat::Identity(), 2.0);
  EXPECT_LT(m.t90_s, 1.0);
  EXPECT_LT(m.overshoot, 0.15);
  EXPECT_LT(m.max_cross, 1e-6);
}

TEST(Controller, IntegratorRejectsAConstantDisturbance) {
  // 2 N world-x push at hover: P alone would leave 2 / (m Kp) = 2 / 21 = 0.095 m/s; the
  // integrator removes it (slow mode ~ Kp / Ki = 4.7 s).
  VehicleSimulator sim(VehicleSimParams::omnicopter_default());
  Disturbance d;
  d.force_W = Vec3(2.0, 0, 0);
  sim.set_disturbance(d);
  sim.advance(1.0);
  const double v1 = std::abs(sim.state().v_B.x());
  sim.advance(14.0);
  const double v15 = std::abs(sim.state().v_B.x());
  EXPECT_GT(v1, 0.03);
  EXPECT_LT(v15, 0.01);
  EXPECT_LT(v15, 0.2 * v1);
}

TEST(Controller, FeedForwardAndSaturation) {
  // At v* = v (no error) the output is the pure feed-forward:
  // F = m w x v - R^T m g_W + c_v v, tau = w x J w + c_w w.
  const RigidBodyParams body;
  VelocityController c(ControllerParams{}, body);
  RigidBodyState s;
  s.T_W_B.q_W_B = Quat(Eigen::AngleAxisd(1.0, Vec3(1, 1, 0).normalized()));
  s.v_B = Vec3(0.4, -0.2, 0.1);
  s.omega_B = Vec3(0.3, 0.5, -0.2);
  const Wrench w = c.update(s, s.twist_B(), 0.004);
  const Mat3 J = body.inertia_kgm2;
  const Vec3 F = 3.0 * s.omega_B.cross(s.v_B) + s.T_W_B.q_W_B.conjugate() * Vec3(0, 0, 3.0 * 9.81) + 0.5 * s.v_B;
  const Vec3 tau = s.omega_B.cross(J * s.omega_B) + 0.05 * s.omega_B;
  EXPECT_LT((w.force_B - F).norm(), 1e-12);
  EXPECT_LT((w.torque_B - tau).norm(), 1e-12);
  EXPECT_FALSE(c.saturated());

  // A huge error saturates the commanded accelerations by norm and freezes the integrators.
  Twist far;
  far.v_B = Vec3(30, 40, 0);
  far.omega_B = Vec3(0, 0, -100);
  RigidBodyState rest;
  const Vec3 iv0 = c.linear_integral();
  c.update(rest, far, 0.004);
  EXPECT_TRUE(c.saturated());
  EXPECT_NEAR(c.accel_command_B().norm(), 5.0, 1e-12);
  EXPECT_NEAR(c.accel_command_B().normalized().dot(Vec3(0.6, 0.8, 0)), 1.0, 1e-12);
  EXPECT_NEAR(c.angular_accel_command_B().norm(), 7.0, 1e-12);
  EXPECT_EQ(c.linear_integral(), iv0);
}

TEST(Controller, IntegratorIsClamped) {
  // A small persistent error (no saturation) winds the integrator up to the clamp only:
  // |Ki int| <= 2 m/s^2.
  VelocityController c(ControllerParams{}, RigidBodyParams{});
  Twist cmd;
  cmd.v_B = Vec3(0.1, 0, 0);
  cmd.omega_B = Vec3(0, -0.1, 0);
  RigidBodyState rest;
  for (int i = 0; i < 100000; ++i) c.update(rest, cmd, 0.004);
  EXPECT_NEAR(1.5 * c.linear_integral().x(), 2.0, 1e-12);
  EXPECT_NEAR(1.5 * c.angular_integral().y(), -2.0, 1e-12);
  EXPECT_NEAR(c.accel_command_B().x(), 7.0 * 0.1 + 2.0, 1e-12);
}

TEST(VehicleSim, AdvanceInPiecesEqualsAdvanceAtOnce) {
  VehicleSimParams p = VehicleSimParams::omnicopter_default();
  VehicleSimulator a(p), b(p);
  Twist c;
  c.v_B = Vec3(0.3, -0.2, 0.1);
  c.omega_B = Vec3(0.1, 0.2, -0.3);
  a.set_command(c);
  b.set_command(c);
  a.advance(0.6);
  for (int i = 0; i < 3; ++i) b.advance(0.2);  // 0.2 s is 200 steps each, no drift
  EXPECT_EQ(a.physics_steps(), 600);
  EXPECT_EQ(b.physics_steps(), 600);
  EXPECT_EQ(a.state().T_W_B.p_W, b.state().T_W_B.p_W);
  EXPECT_EQ(a.state().T_W_B.q_W_B.coeffs(), b.state().T_W_B.q_W_B.coeffs());
  EXPECT_EQ(a.state().v_B, b.state().v_B);
  // A remainder below one step carries over.
  VehicleSimulator d(p);
  d.advance(0.0004);
  EXPECT_EQ(d.physics_steps(), 0);
  d.advance(0.0007);
  EXPECT_EQ(d.physics_steps(), 1);
  d.advance(-1.0);
  EXPECT_EQ(d.physics_steps(), 1);
}

TEST(VehicleSim, ValidateNamesFieldAndValue) {
  VehicleSimParams p = VehicleSimParams::omnicopter_default();
  EXPECT_TRUE(p.validate().empty());
  p.physics_rate_hz = 400.0;
  p.controller.rate_hz = 50.0;
  p.body.mass_kg = 0.0;
  const auto problems = p.validate();
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_NE(problems[0].find("mass_kg"), std::string::npos);
  EXPECT_NE(problems[1].find("controller.rate_hz"), std::string::npos);
  EXPECT_NE(problems[1].find("50"), std::string::npos);
  EXPECT_NE(problems[2].find("physics_rate_hz"), std::string::npos);
  EXPECT_NE(problems[2].find("400"), std::string::npos);
  EXPECT_THROW(VehicleSimulator{p}, std::invalid_argument);
}

}  // namespace
}  // namespace OMNIDWA_UNITY_ID
}  // namespace omnidwa::sim
