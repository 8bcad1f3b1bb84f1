#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "omnidwa/geometry.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

// Reference: classical RK4 on dp/dt = R(q) v_B, dq/dt = 0.5 q (0, omega_B), fine steps,
// renormalising q after each step.
Pose rk4(const Pose& T0, const Twist& xi, double t, int steps) {
  const double h = t / steps;
  Vec3 p = T0.p_W;
  Eigen::Vector4d q(T0.q_W_B.w(), T0.q_W_B.x(), T0.q_W_B.y(), T0.q_W_B.z());
  auto f = [&](const Eigen::Vector4d& qq, Vec3& dp, Eigen::Vector4d& dq) {
    const Quat Q(qq[0], qq[1], qq[2], qq[3]);
    dp = Q.normalized() * xi.v_B;
    const Quat W(0, xi.omega_B.x(), xi.omega_B.y(), xi.omega_B.z());
    const Quat d = Q * W;
    dq = 0.5 * Eigen::Vector4d(d.w(), d.x(), d.y(), d.z());
  };
  for (int s = 0; s < steps; ++s) {
    Vec3 dp1, dp2, dp3, dp4;
    Eigen::Vector4d dq1, dq2, dq3, dq4;
    f(q, dp1, dq1);
    f(q + 0.5 * h * dq1, dp2, dq2);
    f(q + 0.5 * h * dq2, dp3, dq3);
    f(q + h * dq3, dp4, dq4);
    p += h / 6.0 * (dp1 + 2 * dp2 + 2 * dp3 + dp4);
    q += h / 6.0 * (dq1 + 2 * dq2 + 2 * dq3 + dq4);
    q.normalize();
  }
  return {p, Quat(q[0], q[1], q[2], q[3])};
}

void expect_close(const Pose& a, const Pose& b, double tol) {
  EXPECT_LT((a.p_W - b.p_W).norm(), tol);
  EXPECT_LT(rotation_angle(a.q_W_B, b.q_W_B), tol);
}

}  // namespace

TEST(Geometry, PureTranslationIsExact) {
  Pose T0{Vec3(1, 2, 3), Quat(Eigen::AngleAxisd(0.7, Vec3(0, 0, 1)))};
  Twist xi{Vec3(0.5, -0.2, 0.1), Vec3::Zero()};
  const Pose T = integrate_twist(T0, xi, 2.0);
  // p = p0 + R0 * v * t exactly; orientation unchanged.
  EXPECT_LT((T.p_W - (T0.p_W + T0.q_W_B * (xi.v_B * 2.0))).norm(), 1e-15);
  EXPECT_LT(rotation_angle(T.q_W_B, T0.q_W_B), 1e-15);
  expect_close(T, rk4(T0, xi, 2.0, 2000), 1e-9);
}

TEST(Geometry, PureRotationAboutZ) {
  Twist xi{Vec3::Zero(), Vec3(0, 0, M_PI / 2)};
  const Pose T = integrate_twist(Pose{}, xi, 1.0);
  // A quarter turn about z: x axis maps to y axis; origin stays.
  EXPECT_LT(T.p_W.norm(), 1e-15);
  EXPECT_LT((T.q_W_B * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-15);
  expect_close(T, rk4(Pose{}, xi, 1.0, 2000), 1e-9);
}

TEST(Geometry, ScrewMotionMatchesHelix) {
  // v_B = (1, 0, 0.2), omega_B = (0, 0, 1) for t = pi: a half helix of radius 1 about an
  // axis through (0, 1, 0): ends at (0, 2, 0.2 pi) facing -x.
  Twist xi{Vec3(1, 0, 0.2), Vec3(0, 0, 1)};
  const Pose T = integrate_twist(Pose{}, xi, M_PI);
  EXPECT_LT((T.p_W - Vec3(0, 2, 0.2 * M_PI)).norm(), 1e-14);
  EXPECT_LT((T.q_W_B * Vec3::UnitX() - Vec3(-1, 0, 0)).norm(), 1e-14);
}

TEST(Geometry, RandomScrewsMatchRk4) {
  std::mt19937_64 rng(7);
  for (int n = 0; n < 40; ++n) {
    Pose T0{test::random_vec(rng, -5, 5), test::random_quat(rng)};
    Twist xi{test::random_vec(rng, -1.5, 1.5), test::random_vec(rng, -2, 2)};
    const double t = 1.0;
    expect_close(integrate_twist(T0, xi, t), rk4(T0, xi, t, 4000), 1e-9);
  }
}

TEST(Geometry, NearZeroAngularSpeedIsStable) {
  std::mt19937_64 rng(11);
  for (double w : {1e-20, 1e-12, 1e-8, 1e-6, 1e-4, 9.99e-4, 1.001e-3, 1e-2}) {
    Pose T0{test::random_vec(rng, -1, 1), test::random_quat(rng)};
    Twist xi{Vec3(0.8, -0.3, 0.5), Vec3(w, -0.5 * w, 0.25 * w)};
    const Pose T = integrate_twist(T0, xi, 1.0);
    ASSERT_TRUE(all_finite(T)) << "w=" << w;
    EXPECT_NEAR(T.q_W_B.norm(), 1.0, 1e-15) << "w=" << w;
    expect_close(T, rk4(T0, xi, 1.0, 1000), 1e-9);
  }
  // Exactly zero angular velocity: no division by zero.
  const Pose T = integrate_twist(Pose{}, Twist{Vec3(1, 0, 0), Vec3::Zero()}, 1.0);
  EXPECT_TRUE(all_finite(T));
  EXPECT_LT((T.p_W - Vec3(1, 0, 0)).norm(), 1e-16);
}

TEST(Geometry, IncrementComposes) {
  // exp(2t xi) = exp(t xi) * exp(t xi) for a constant twist.
  Twist xi{Vec3(0.3, 0.4, -0.2), Vec3(0.5, -0.7, 0.9)};
  const Pose a = twist_increment(xi, 0.4);
  const Pose b = a.compose(a);
  const Pose c = twist_increment(xi, 0.8);
  expect_close(b, c, 1e-14);
}

TEST(Geometry, RotationAngleHandlesDoubleCover) {
  Quat q(Eigen::AngleAxisd(0.3, Vec3(1, 0, 0)));
  Quat neg(-q.w(), -q.x(), -q.y(), -q.z());
  EXPECT_NEAR(rotation_angle(q, neg), 0.0, 1e-15);
  EXPECT_NEAR(rotation_angle(Quat::Identity(), q), 0.3, 1e-12);
}
}  // namespace OMNIDWA_UNITY_ID
