#include "omnidwa/vehicle.hpp"
#include "omnidwa/validation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace omnidwa {
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

using ::testing::HasSubstr;

VehicleModel two_sphere_model() {
  VehicleModel m;
  m.name = "test";
  m.spheres = {{Vec3(0.1, 0.0, 0.0), 0.1}, {Vec3(-0.1, 0.0, 0.0), 0.1}};
  m.inflation_m = 0.05;
  return m;
}

// The only problem of `m`, which must have exactly one.
std::string only_problem(const VehicleModel& m) {
  const auto p = m.validate();
  EXPECT_EQ(p.size(), 1u) << ::testing::PrintToString(p);
  return p.empty() ? std::string() : p.front();
}

TEST(VehicleModel, ValidModelHasNoProblems) {
  EXPECT_TRUE(two_sphere_model().validate().empty());
  EXPECT_TRUE(Limits{}.validate().empty());
}

TEST(VehicleModel, NoSpheres) {
  VehicleModel m = two_sphere_model();
  m.spheres.clear();
  EXPECT_THAT(only_problem(m), HasSubstr("spheres"));
  EXPECT_THAT(only_problem(m), HasSubstr("got none"));
}

TEST(VehicleModel, NonPositiveOrNonFiniteRadius) {
  VehicleModel m = two_sphere_model();
  m.spheres[1].radius_m = -0.5;
  EXPECT_THAT(only_problem(m), HasSubstr("spheres[1].radius_m"));
  EXPECT_THAT(only_problem(m), HasSubstr("-0.5"));
  m.spheres[1].radius_m = 0.0;
  EXPECT_THAT(only_problem(m), HasSubstr("spheres[1].radius_m must be finite and > 0, got 0"));
  m.spheres[1].radius_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(only_problem(m), HasSubstr("spheres[1].radius_m"));
  EXPECT_THAT(only_problem(m), HasSubstr("nan"));
  m.spheres[1].radius_m = std::numeric_limits<double>::infinity();
  EXPECT_THAT(only_problem(m), HasSubstr("inf"));
}

TEST(VehicleModel, NonFiniteCenter) {
  VehicleModel m = two_sphere_model();
  m.spheres[0].center_B.y() = std::numeric_limits<double>::infinity();
  EXPECT_THAT(only_problem(m), HasSubstr("spheres[0].center"));
  EXPECT_THAT(only_problem(m), HasSubstr("(0.1, inf, 0)"));
}

TEST(VehicleModel, NegativeOrNonFiniteInflation) {
  VehicleModel m = two_sphere_model();
  m.inflation_m = -0.25;
  EXPECT_THAT(only_problem(m), HasSubstr("inflation_m must be finite and >= 0, got -0.25"));
  m.inflation_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(only_problem(m), HasSubstr("inflation_m"));
  m.inflation_m = 0.0;  // zero inflation is allowed
  EXPECT_TRUE(m.validate().empty());
}

TEST(VehicleModel, NonPositiveLimitsNameTheAxis) {
  VehicleModel m = two_sphere_model();
  m.limits.velocity_max[4] = 0.0;
  EXPECT_THAT(only_problem(m), HasSubstr("limits.velocity_max.wy must be finite and > 0, got 0"));
  m = two_sphere_model();
  m.limits.acceleration_max[1] = -2.0;
  EXPECT_THAT(only_problem(m), HasSubstr("limits.acceleration_max.vy"));
  EXPECT_THAT(only_problem(m), HasSubstr("-2"));
  m = two_sphere_model();
  m.limits.velocity_max[5] = std::numeric_limits<double>::infinity();
  EXPECT_THAT(only_problem(m), HasSubstr("limits.velocity_max.wz"));
  EXPECT_THAT(only_problem(m), HasSubstr("inf"));
}

TEST(VehicleModel, CameraQuaternionMustBeUnit) {
  VehicleModel m = two_sphere_model();
  m.camera.T_B_C.q_W_B = Quat(2.0, 0.0, 0.0, 0.0);
  EXPECT_THAT(only_problem(m), HasSubstr("camera.pose"));
  EXPECT_THAT(only_problem(m), HasSubstr("norm 2"));
  m.camera.T_B_C.q_W_B = Quat::Identity();
  m.camera.T_B_C.p_W.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(only_problem(m), HasSubstr("camera.pose must be finite"));
}

TEST(VehicleModel, EveryProblemIsReported) {
  VehicleModel m = two_sphere_model();
  m.spheres[0].radius_m = -1.0;
  m.spheres[1].radius_m = 0.0;
  m.inflation_m = -1.0;
  m.limits.velocity_max[0] = 0.0;
  m.limits.acceleration_max[5] = 0.0;
  EXPECT_EQ(m.validate().size(), 5u);
}

TEST(VehicleModel, ThrowIfInvalidListsProblems) {
  EXPECT_NO_THROW(throw_if_invalid({}, "vehicle"));
  try {
    throw_if_invalid({"a bad", "b bad"}, "vehicle 'x'");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_THAT(msg, HasSubstr("vehicle 'x'"));
    EXPECT_THAT(msg, HasSubstr("a bad"));
    EXPECT_THAT(msg, HasSubstr("b bad"));
  }
}

TEST(VehicleModel, InflatedRadius) {
  const VehicleModel m = two_sphere_model();
  EXPECT_DOUBLE_EQ(m.inflated_radius(0), 0.15);
}

TEST(VehicleModel, BoundingSphereOfTwoHandPlacedSpheres) {
  // A: centre (1, 0, 0), r 0.5; B: centre (-1, 0, 0), r 0.25. Bounding box of the spheres:
  // x in [-1.25, 1.5], y and z in [-0.5, 0.5] -> centre (0.125, 0, 0). Radius:
  // max(|1 - 0.125| + 0.5, |-1 - 0.125| + 0.25) = max(1.375, 1.375) = 1.375, which is also the
  // smallest possible (half of the 2.75 m x-extent).
  VehicleModel m;
  m.spheres = {{Vec3(1.0, 0.0, 0.0), 0.5}, {Vec3(-1.0, 0.0, 0.0), 0.25}};
  const Sphere b = m.bounding_sphere();
  EXPECT_NEAR((b.center_B - Vec3(0.125, 0.0, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(b.radius_m, 1.375);

  // Off-axis pair: A (0, 0, 1) r 0.1, B (0, 2, 1) r 0.3. Box: x in [-0.3, 0.3], y in
  // [-0.1, 2.3], z in [0.7, 1.3] -> centre (0, 1.1, 1); radius max(1.1 + 0.1, 0.9 + 0.3) = 1.2.
  m.spheres = {{Vec3(0.0, 0.0, 1.0), 0.1}, {Vec3(0.0, 2.0, 1.0), 0.3}};
  const Sphere c = m.bounding_sphere();
  EXPECT_NEAR((c.center_B - Vec3(0.0, 1.1, 1.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(c.radius_m, 1.2, 1e-12);
  for (const auto& s : m.spheres)
    EXPECT_LE((s.center_B - c.center_B).norm() + s.radius_m, c.radius_m + 1e-12);
}

TEST(VehicleModel, BoundingSphereOfOneSphereIsItself) {
  VehicleModel m;
  m.spheres = {{Vec3(0.3, -0.2, 0.1), 0.4}};
  const Sphere b = m.bounding_sphere();
  EXPECT_NEAR((b.center_B - Vec3(0.3, -0.2, 0.1)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(b.radius_m, 0.4, 1e-15);
}

}  // namespace
}  // namespace OMNIDWA_UNITY_ID
}  // namespace omnidwa
