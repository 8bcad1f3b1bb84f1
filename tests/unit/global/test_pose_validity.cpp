#include <gtest/gtest.h>

#include <random>

#include "omnidwa/collision.hpp"
#include "omnidwa/global/pose_validity.hpp"
#include "omnidwa_test_support.hpp"
#include "omnidwa_test_vehicle.hpp"

namespace omnidwa::global {
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

// eq. 1 by hand: some inflated sphere centre strictly closer than r_inf to some point.
bool eq1_brute(const VehicleModel& v, const Pose& T, const std::vector<Vec3>& pts) {
  for (std::size_t i = 0; i < v.spheres.size(); ++i) {
    const Vec3 c = T.p_W + T.q_W_B * v.spheres[i].center_B;
    const double r = v.inflated_radius(i);
    for (const Vec3& o : pts)
      if (squared_distance(c, o) < r * r) return true;
  }
  return false;
}

std::vector<Vec3> random_cloud(std::mt19937_64& rng, int n) {
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) p.push_back(test::random_vec(rng, -2.0, 2.0));
  return p;
}

TEST(PoseValidity, AgreesWithEq1OnRandomPoses) {
  const VehicleModel v = test::omnicopter();
  std::mt19937_64 rng(14);
  int valid = 0, invalid = 0;
  for (int cloud = 0; cloud < 4; ++cloud) {
    const std::vector<Vec3> pts = random_cloud(rng, 40);
    const KdTreeMap map(pts);
    const PoseValidity pv(v, &map);
    for (int k = 0; k < 2000; ++k) {
      const Pose T{test::random_vec(rng, -2.5, 2.5), test::random_quat(rng)};
      const bool expect_valid = !eq1_brute(v, T, pts);
      ASSERT_EQ(pv.valid(T), expect_valid) << "cloud " << cloud << " pose " << k;
      ASSERT_EQ(pv.first_contact(T).has_value(), !expect_valid);
      expect_valid ? ++valid : ++invalid;
    }
  }
  EXPECT_GT(valid, 500);  // both answers exercised
  EXPECT_GT(invalid, 500);
}

TEST(PoseValidity, SecondSetCountsAndContactNamesSphereAndPoint) {
  const VehicleModel v = test::omnicopter();
  const KdTreeMap empty_static(std::vector<Vec3>{Vec3(50, 50, 50)});
  const Vec3 o(0.43875 * std::cos(22.5 * kPi / 180), 0.43875 * std::sin(22.5 * kPi / 180), 0.1 + 0.15);
  const KdTreeMap unknown(std::vector<Vec3>{o});
  const PoseValidity without(v, &empty_static), with(v, &empty_static, &unknown);
  const Pose T{Vec3::Zero(), Quat::Identity()};
  EXPECT_TRUE(without.valid(T));
  ASSERT_FALSE(with.valid(T));
  const auto c = with.first_contact(T);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->sphere, 0);  // rotor sphere 0 at 22.5 deg, z = +0.1: 0.15 m below the point < 0.17 m
  EXPECT_TRUE(c->unknown);
  EXPECT_TRUE(c->obstacle_W.isApprox(o));
  EXPECT_NE(c->text().find("sphere 0"), std::string::npos);
  EXPECT_NE(c->text().find("unknown obstacle point"), std::string::npos);
}

TEST(PoseValidity, MotionCheckFindsAThinWallBetweenValidEnds) {
  const VehicleModel v = test::omnicopter();
  std::vector<Vec3> wall;  // a wall x = 0, |y| <= 2, z in [0, 3] at 0.05 m
  for (double y = -2; y <= 2; y += 0.05)
    for (double z = 0; z <= 3; z += 0.05) wall.push_back(Vec3(0, y, z));
  const KdTreeMap map(wall);
  const PoseValidity pv(v, &map);
  const Pose a{Vec3(-1.5, 0, 1.5), Quat::Identity()}, b{Vec3(1.5, 0, 1.5), Quat::Identity()};
  ASSERT_TRUE(pv.valid(a));
  ASSERT_TRUE(pv.valid(b));
  int checks = 0;
  EXPECT_FALSE(pv.motion_valid(a, b, v.inflation_m, &checks));
  EXPECT_GT(checks, 1);
  // Beside the wall the same motion is valid, and every sphere moved <= the resolution.
  const Pose c{Vec3(-1.5, 3.0, 1.5), Quat::Identity()}, d{Vec3(1.5, 3.0, 1.5), Quat(Eigen::AngleAxisd(1.0, Vec3::UnitZ()))};
  checks = 0;
  EXPECT_TRUE(pv.motion_valid(c, d, v.inflation_m, &checks));
  EXPECT_GE(checks, static_cast<int>(pv.max_sphere_displacement_m(c, d) / v.inflation_m));
}

}  // namespace
// A stalled start inside the inflation margin of O_u (margin recovery can leave the vehicle
// there): with the margin ramp it is valid, and poses farther away need the full margin.
TEST(PoseValidity, RampAdmitsAStartInsideTheInflationMarginOfUnknown) {
  const VehicleModel v = test::omnicopter();
  const KdTreeMap stat({Vec3(50, 50, 0)});
  const Pose start(Vec3(0, 0, 1.5), Quat::Identity());
  // An O_u point 1 cm inside sphere 0's inflated radius.
  const Vec3 c0 = start.transform(v.spheres[0].center_B);
  const KdTreeMap unk({c0 + Vec3(v.inflated_radius(0) - 0.01, 0, 0)});
  PoseValidity pv(v, &stat, &unk, 0.25);
  EXPECT_FALSE(pv.valid(start));
  pv.ramp_margin_from(start);
  EXPECT_TRUE(pv.valid(start));
  // Moving towards the point is not valid (the margin grows with the distance from the start).
  EXPECT_FALSE(pv.valid(Pose(Vec3(0.05, 0, 1.5), Quat::Identity())));
  // The bare spheres still bound it: a start whose bare sphere holds the point stays invalid.
  const KdTreeMap inside({c0 + Vec3(v.spheres[0].radius_m - 0.01, 0, 0)});
  PoseValidity pv2(v, &stat, &inside, 0.25);
  pv2.ramp_margin_from(start);
  EXPECT_FALSE(pv2.valid(start));
}


// Margin 0 (only the inflation): the ramp still admits a start inside the inflation of O_u, and
// the full eq. 1 holds again a few cm away.
TEST(PoseValidity, RampWithoutMarginAdmitsTheStartOnly) {
  const VehicleModel v = test::omnicopter();
  const KdTreeMap stat({Vec3(50, 50, 0)});
  const Pose start(Vec3(0, 0, 1.5), Quat::Identity());
  const Vec3 c0 = start.transform(v.spheres[0].center_B);
  const KdTreeMap unk({c0 + Vec3(v.inflated_radius(0) - 0.01, 0, 0)});
  PoseValidity pv(v, &stat, &unk, 0.0);
  EXPECT_FALSE(pv.valid(start));
  pv.ramp_margin_from(start);
  EXPECT_TRUE(pv.valid(start));
  EXPECT_FALSE(pv.valid(Pose(Vec3(0.02, 0, 1.5), Quat::Identity())));  // nearer: eq. 1 violated more
  // Straight away by 5 cm: clear of the full inflation (the ramp reached 0 after 1 cm).
  EXPECT_TRUE(pv.valid(Pose(Vec3(-0.05, 0, 1.5), Quat::Identity())));
}

// Wedged: leaving sideways gains clearance from the point at only ~0.45 m per m. With the
// default rate 1 the margin grows faster than that (every sideways pose invalid); at 0.3 it does
// not, and the full margin applies once the vehicle is clear.
TEST(PoseValidity, RampRateLetsAWedgedStartLeaveSideways) {
  const VehicleModel v = test::omnicopter();
  const KdTreeMap stat({Vec3(50, 50, 0)});
  const Pose start(Vec3(0, 0, 1.5), Quat::Identity());
  const Vec3 c0 = start.transform(v.spheres[0].center_B);
  // A point ahead of sphere 0, a little to its -y side, 1 cm inside the inflated radius.
  const Vec3 dir = Vec3(1.0, -0.5, 0).normalized();
  const KdTreeMap unk({c0 + dir * (v.inflated_radius(0) - 0.01)});
  const Pose side(Vec3(0, 0.1, 1.5), Quat::Identity());  // 10 cm to +y
  PoseValidity fast(v, &stat, &unk, 0.25);
  fast.ramp_margin_from(start, 1.0);
  EXPECT_TRUE(fast.valid(start));
  EXPECT_FALSE(fast.valid(side));
  PoseValidity slow(v, &stat, &unk, 0.25);
  slow.ramp_margin_from(start, 0.3);
  EXPECT_TRUE(slow.valid(start));
  EXPECT_TRUE(slow.valid(side));
  // Far from the start (> 0.26 / 0.3 m): the full 0.25 m margin is required again. Sphere 4
  // (the rear one) 2 cm inside r_inf + 0.25 of the point: invalid, though clear by eq. 1.
  const Vec3 q = c0 + dir * (v.inflated_radius(0) - 0.01);
  const double need = v.inflated_radius(4) + 0.25;
  const Pose far(q - v.spheres[4].center_B + Vec3(need - 0.02, 0, 0), Quat::Identity());
  ASSERT_GT((far.p_W - start.p_W).norm(), 0.26 / 0.3);
  EXPECT_FALSE(slow.valid(far));
  EXPECT_TRUE(PoseValidity(v, &stat, &unk, 0.0).valid(far));
  EXPECT_THROW(slow.ramp_margin_from(start, 0.0), std::invalid_argument);
}

// Wedged between two points (1 cm inside r_inf of sphere 0 ahead and sphere 4 behind): a slide
// upwards gains clearance only to second order. Ramped at once (hold 0, rate 0.3) it is invalid;
// with the start's margin held for 0.3 m it is valid, and moving into either point is not.
TEST(PoseValidity, HeldMarginLetsAWedgedStartSlideOut) {
  const VehicleModel v = test::omnicopter();
  const KdTreeMap stat({Vec3(50, 50, 0)});
  const Pose start(Vec3(0, 0, 1.5), Quat::Identity());
  const Vec3 c0 = start.transform(v.spheres[0].center_B), c4 = start.transform(v.spheres[4].center_B);
  const KdTreeMap unk({c0 + Vec3(v.inflated_radius(0) - 0.01, 0, 0), c4 - Vec3(v.inflated_radius(4) - 0.01, 0, 0)});
  const Pose up(Vec3(0, 0, 1.58), Quat::Identity());
  PoseValidity at_once(v, &stat, &unk, 0.25);
  at_once.ramp_margin_from(start, 0.3, false, 0.0);
  EXPECT_TRUE(at_once.valid(start));
  EXPECT_FALSE(at_once.valid(up));
  PoseValidity held(v, &stat, &unk, 0.25);
  held.ramp_margin_from(start, 0.3, false, 0.3);
  EXPECT_TRUE(held.valid(start));
  EXPECT_TRUE(held.valid(up));
  EXPECT_TRUE(held.motion_valid(start, up, v.inflation_m));
  EXPECT_FALSE(held.valid(Pose(Vec3(0.02, 0, 1.5), Quat::Identity())));   // deeper into the one ahead
  EXPECT_FALSE(held.valid(Pose(Vec3(-0.02, 0, 1.5), Quat::Identity())));  // ... or the one behind
  EXPECT_THROW(held.ramp_margin_from(start, 0.3, false, -1.0), std::invalid_argument);
}

}  // namespace OMNIDWA_UNITY_ID
}  // namespace omnidwa::global
