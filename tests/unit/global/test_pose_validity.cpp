#include <gtest/gtest.h>

#include <random>

#include "omnidwa/collision.hpp"
#include "omnidwa/global/pose_validity.hpp"
#include "omnidwa_test_support.hpp"
#include "omnidwa_test_vehicle.hpp"

namespace omnidwa::global {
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

}  // namespace omnidwa::global
