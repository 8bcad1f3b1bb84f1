#include <gtest/gtest.h>

#include <cmath>

#include "omnidwa/sim/rigid_body.hpp"

namespace omnidwa::sim {
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

RigidBodyParams no_drag() {
  RigidBodyParams p;
  p.linear_drag_N_per_mps = 0.0;
  p.angular_drag_Nm_per_radps = 0.0;
  return p;
}

RigidBodyState run(const RigidBody& body, RigidBodyState x, const Wrench& w, double dt, int steps,
                   const Disturbance& d = {}) {
  for (int i = 0; i < steps; ++i) x = body.step(x, w, dt, d);
  return x;
}

TEST(RigidBody, FreeFallMatchesHalfGTSquared) {
  // z(t) = -0.5 g t^2 = -4.905 m and v_z = -g t = -9.81 m/s at t = 1 s. RK4 is exact for
  // a polynomial of degree <= 4, so only rounding remains.
  const RigidBody body(no_drag());
  RigidBodyState x;
  x.T_W_B.p_W = Vec3(1.0, 2.0, 3.0);
  const RigidBodyState y = run(body, x, {}, 1e-3, 1000);
  EXPECT_NEAR(y.T_W_B.p_W.z(), 3.0 - 4.905, 1e-9);
  EXPECT_NEAR(y.T_W_B.p_W.x(), 1.0, 1e-12);
  EXPECT_NEAR(y.T_W_B.p_W.y(), 2.0, 1e-12);
  EXPECT_NEAR(y.v_B.z(), -9.81, 1e-9);
  EXPECT_NEAR(y.v_B.head<2>().norm(), 0.0, 1e-12);
}

TEST(RigidBody, FreeFallAtAnAttitudeIsStillVerticalInTheWorld) {
  // Gravity seen in B is R^T g_W: v_B(1 s) = R^T (0, 0, -9.81); p_W drops 4.905 m.
  const RigidBody body(no_drag());
  RigidBodyState x;
  x.T_W_B.q_W_B = Quat(0.3, -0.5, 0.2, 0.7).normalized();
  const RigidBodyState y = run(body, x, {}, 1e-3, 1000);
  EXPECT_NEAR((y.T_W_B.p_W - Vec3(0, 0, -4.905)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((y.v_B - x.T_W_B.q_W_B.conjugate() * Vec3(0, 0, -9.81)).norm(), 0.0, 1e-9);
  EXPECT_LT(rotation_angle(y.T_W_B.q_W_B, x.T_W_B.q_W_B), 1e-12);
}

TEST(RigidBody, BodyForceEqualToWeightHovers) {
  // F_B = R^T m g e_z exactly cancels gravity at any attitude.
  const RigidBody body(RigidBodyParams{});
  RigidBodyState x;
  x.T_W_B.q_W_B = Quat(Eigen::AngleAxisd(2.0, Vec3(1, 2, 3).normalized()));
  Wrench w;
  w.force_B = x.T_W_B.q_W_B.conjugate() * Vec3(0, 0, 3.0 * 9.81);
  const RigidBodyState y = run(body, x, w, 1e-3, 2000);
  EXPECT_LT(y.T_W_B.p_W.norm(), 1e-12);
  EXPECT_LT(y.v_B.norm(), 1e-12);
}

TEST(RigidBody, PureTorqueAboutAPrincipalAxis) {
  // tau_z = 0.36 N m, J_zz = 0.18 kg m^2: omega_z = 2 rad/s after 1 s, rotated by
  // 0.5 * 2 * 1^2 = 1 rad about z. Along x: tau = 0.24 with J_xx = 0.12 likewise.
  const RigidBody body(no_drag());
  for (int axis = 0; axis < 3; ++axis) {
    const double J = body.params().inertia_kgm2(axis, axis);
    Wrench w;
    w.torque_B(axis) = 2.0 * J;
    RigidBodyState x;
    x.T_W_B.p_W = Vec3(0, 0, 10);
    Disturbance hold;
    hold.force_W = Vec3(0, 0, 3.0 * 9.81);  // cancel gravity: the origin must not move
    const RigidBodyState y = run(body, x, w, 1e-3, 1000, hold);
    Vec3 expected_w = Vec3::Zero();
    expected_w(axis) = 2.0;
    EXPECT_NEAR((y.omega_B - expected_w).norm(), 0.0, 1e-9) << "axis " << axis;
    Vec3 e = Vec3::Zero();
    e(axis) = 1.0;
    const Quat q_expected(Eigen::AngleAxisd(1.0, e));
    EXPECT_LT(rotation_angle(y.T_W_B.q_W_B, q_expected), 1e-9) << "axis " << axis;
    EXPECT_LT((y.T_W_B.p_W - Vec3(0, 0, 10)).norm(), 1e-9);
  }
}

TEST(RigidBody, TorqueFreeSpinAboutAPrincipalAxisConservesMomentumAndEnergy) {
  // omega = 3 rad/s about z (principal): omega x J omega = 0, so omega stays constant,
  // E = 0.5 * 0.18 * 9 = 0.81 J, L_W = (0, 0, 0.54), and the body turns 30 rad in 10 s.
  const RigidBody body(no_drag());
  RigidBodyState x;
  x.omega_B = Vec3(0, 0, 3);
  Disturbance hold;
  hold.force_W = Vec3(0, 0, 3.0 * 9.81);
  const double E0 = body.kinetic_energy_J(x);
  const Vec3 L0 = body.angular_momentum_W(x);
  EXPECT_NEAR(E0, 0.81, 1e-15);
  RigidBodyState y = x;
  for (int i = 0; i < 10000; ++i) {
    y = body.step(y, {}, 1e-3, hold);
    ASSERT_NEAR(body.kinetic_energy_J(y), E0, 1e-9 * E0);
    ASSERT_LT((body.angular_momentum_W(y) - L0).norm(), 1e-9 * L0.norm());
  }
  EXPECT_LT(rotation_angle(y.T_W_B.q_W_B, Quat(Eigen::AngleAxisd(30.0, Vec3::UnitZ()))), 1e-9);
}

TEST(RigidBody, TorqueFreeTumbleConservesMomentumAndEnergyClosely) {
  // A general (non-principal) spin: omega precesses, but E and L_W are invariants. RK4's
  // O(h^5) local error with |omega| h ~ 3e-3 gives a measured drift of ~1e-12 over 10 s;
  // 1e-8 leaves room while still catching a wrong gyroscopic sign or quaternion update.
  const RigidBody body(no_drag());
  RigidBodyState x;
  x.omega_B = Vec3(1.0, 0.4, 3.0);
  Disturbance hold;
  hold.force_W = Vec3(0, 0, 3.0 * 9.81);
  const double E0 = body.kinetic_energy_J(x);
  const Vec3 L0 = body.angular_momentum_W(x);
  const RigidBodyState y = run(body, x, {}, 1e-3, 10000, hold);
  EXPECT_NEAR(body.kinetic_energy_J(y), E0, 1e-8 * E0);
  EXPECT_LT((body.angular_momentum_W(y) - L0).norm(), 1e-8 * L0.norm());
  EXPECT_GT((y.omega_B - x.omega_B).norm(), 0.1);  // it does precess
  EXPECT_NEAR(y.T_W_B.q_W_B.norm(), 1.0, 1e-15);
}

TEST(RigidBody, LinearDragDecaysVelocityExponentially) {
  // No gravity: m dv/dt = -c v -> v(t) = v0 exp(-c t / m), exp(-0.5 * 2 / 3) = 0.71653;
  // p(t) = v0 (m / c) (1 - exp(-c t / m)).
  RigidBodyParams p;
  p.gravity_mps2 = 0.0;
  const RigidBody body(p);
  RigidBodyState x;
  x.v_B = Vec3(1.0, -0.5, 2.0);
  const RigidBodyState y = run(body, x, {}, 1e-3, 2000);
  const double decay = std::exp(-0.5 * 2.0 / 3.0);
  EXPECT_LT((y.v_B - decay * x.v_B).norm(), 1e-12);
  EXPECT_LT((y.T_W_B.p_W - x.v_B * (3.0 / 0.5) * (1.0 - decay)).norm(), 1e-12);
}

TEST(RigidBody, AngularDragDecaysSpinExponentially) {
  // About z (principal): J_zz dw/dt = -c_w w -> w(t) = w0 exp(-0.05 t / 0.18).
  RigidBodyParams p;
  p.gravity_mps2 = 0.0;
  const RigidBody body(p);
  RigidBodyState x;
  x.omega_B = Vec3(0, 0, 2.0);
  const RigidBodyState y = run(body, x, {}, 1e-3, 3000);
  EXPECT_NEAR(y.omega_B.z(), 2.0 * std::exp(-0.05 * 3.0 / 0.18), 1e-12);
}

TEST(RigidBody, DragActsAgainstTheVelocityRelativeToTheWind) {
  // Wind 2 m/s along world x, no gravity: the body is carried to the wind speed,
  // v_x(t) = 2 (1 - exp(-c t / m)).
  RigidBodyParams p;
  p.gravity_mps2 = 0.0;
  const RigidBody body(p);
  RigidBodyState x;
  x.T_W_B.q_W_B = Quat(Eigen::AngleAxisd(0.5 * M_PI, Vec3::UnitZ()));  // body x = world y
  Disturbance d;
  d.wind_W = Vec3(2.0, 0, 0);
  const RigidBodyState y = run(body, x, {}, 1e-3, 4000, d);
  const Vec3 v_W = y.T_W_B.q_W_B * y.v_B;
  EXPECT_NEAR(v_W.x(), 2.0 * (1.0 - std::exp(-0.5 * 4.0 / 3.0)), 1e-9);
  EXPECT_NEAR(v_W.y(), 0.0, 1e-12);
}

TEST(RigidBody, StepIgnoresNonPositiveTime) {
  const RigidBody body(RigidBodyParams{});
  RigidBodyState x;
  x.v_B = Vec3(1, 2, 3);
  const RigidBodyState y = body.step(x, {}, 0.0);
  EXPECT_EQ(y.v_B, x.v_B);
  EXPECT_EQ(body.step(x, {}, std::nan("")).v_B, x.v_B);
}

TEST(RigidBody, ValidateNamesFieldAndValue) {
  RigidBodyParams p;
  p.mass_kg = -1.0;
  p.inertia_kgm2(0, 1) = 0.01;  // not symmetric
  p.linear_drag_N_per_mps = -0.5;
  const auto problems = p.validate();
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_NE(problems[0].find("mass_kg"), std::string::npos);
  EXPECT_NE(problems[0].find("-1"), std::string::npos);
  EXPECT_NE(problems[1].find("symmetric"), std::string::npos);
  EXPECT_NE(problems[2].find("linear_drag_N_per_mps"), std::string::npos);
  EXPECT_THROW(RigidBody{p}, std::invalid_argument);

  RigidBodyParams q;
  q.inertia_kgm2 = Vec3(0.1, -0.1, 0.1).asDiagonal();
  ASSERT_EQ(q.validate().size(), 1u);
  EXPECT_NE(q.validate()[0].find("positive definite"), std::string::npos);
  EXPECT_TRUE(RigidBodyParams{}.validate().empty());
}

}  // namespace
}  // namespace OMNIDWA_UNITY_ID
}  // namespace omnidwa::sim
