#include <gtest/gtest.h>

#include <random>

#include "omnidwa/collision.hpp"
#include "omnidwa_test_support.hpp"
#include "omnidwa_test_vehicle.hpp"

using namespace omnidwa;
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {


TEST(Collision, HandPlacedSingleSphere) {
  VehicleModel v;
  v.spheres = {{Vec3(0.5, 0, 0), 0.25}};
  v.inflation_m = 0.25;  // r_inf = 0.5
  CollisionChecker checker(v);
  // Sphere centre at the body's (0.5, 0, 0); obstacle at (1, 0, 0): distance exactly 0.5
  // = r_inf -> not a collision (strict <, eq. 1).
  KdTreeMap at_threshold({Vec3(1.0, 0, 0)});
  EXPECT_FALSE(checker.pose_collides(Pose{}, at_threshold));
  KdTreeMap inside({Vec3(0.9921875, 0, 0)});  // 0.4921875 < 0.5
  EXPECT_TRUE(checker.pose_collides(Pose{}, inside));
  // Turn the body by 180 deg about z: the sphere moves to (-0.5, 0, 0), the obstacle is clear.
  Pose turned{Vec3::Zero(), Quat(Eigen::AngleAxisd(M_PI, Vec3::UnitZ()))};
  EXPECT_FALSE(checker.pose_collides(turned, inside));
}

TEST(Collision, FirstCollidingPoseIndex) {
  VehicleModel v;
  v.spheres = {{Vec3::Zero(), 0.1}};
  v.inflation_m = 0.0;
  TwistBatch tw;
  tw.resize(1);
  tw.set(0, Twist{Vec3(1, 0, 0), Vec3::Zero()});
  RolloutBatch rb;
  rb.resize(1, 10);
  compute_rollouts(Pose{}, tw, 1.0, rb, 0, 1);
  // Poses at x = 0.1, 0.2, ..., 1.0. An obstacle at x = 0.55 is within 0.1 of the poses at
  // 0.5 (k = 4, distance 0.05) first.
  KdTreeMap map({Vec3(0.55, 0, 0)});
  CollisionChecker checker(v);
  EXPECT_EQ(checker.first_collision(rb, 0, map), 4);
  EXPECT_EQ(first_collision_brute_force(v, rb, 0, map.points()), 4);
}

// >= 100,000 seeded random rollouts in random worlds: KD-tree (with and without the
// bounding-sphere early-out) equals the brute-force oracle, first-hit index included;
// a share of cases are constructed so that a sphere is exactly at its threshold.
TEST(Collision, EqualsBruteForceOracleOn100kRollouts) {
  const VehicleModel v = test::omnicopter();
  const CollisionChecker plain(v), early(v, {.bounding_sphere_early_out = true});
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0, 1);
  constexpr int kWorlds = 100, kPerWorld = 1000, K = 10;
  int collisions = 0, threshold_cases = 0, threshold_exact_hits = 0;
  for (int w = 0; w < kWorlds; ++w) {
    std::vector<Vec3> pts;
    const int n = 5 + static_cast<int>(u(rng) * 200);
    for (int i = 0; i < n; ++i) pts.push_back(test::random_vec(rng, -3, 3));
    TwistBatch tw;
    tw.resize(kPerWorld);
    for (int i = 0; i < kPerWorld; ++i)
      tw.set(i, Twist{test::random_vec(rng, -1, 1), test::random_vec(rng, -1, 1)});
    const Pose start{test::random_vec(rng, -1, 1), test::random_quat(rng)};
    RolloutBatch rb;
    rb.resize(kPerWorld, K);
    compute_rollouts(start, tw, 1.0, rb, 0, kPerWorld);
    const KdTreeMap tree(pts);
    for (int i = 0; i < kPerWorld; ++i) {
      const int expect = first_collision_brute_force(v, rb, i, pts);
      ASSERT_EQ(plain.first_collision(rb, i, tree), expect);
      ASSERT_EQ(early.first_collision(rb, i, tree), expect);
      collisions += expect >= 0;
    }
    for (int c = 0; c < 20; ++c) {
      // Threshold cases: a sphere whose centre c0 lies on a dyadic grid and an obstacle
      // exactly r_inf = 0.25 away along x (exact in binary), and one 1/1024 closer.
      VehicleModel one;
      one.spheres = {{Vec3::Zero(), 0.125}};
      one.inflation_m = 0.125;  // r_inf = 0.25, dyadic
      const Vec3 c0(std::round(u(rng) * 64) / 64, std::round(u(rng) * 64) / 64, 0.5);
      RolloutBatch r1;
      r1.resize(1, 1);
      r1.set_pose(0, 0, Pose{c0, Quat::Identity()});
      const std::vector<Vec3> at{c0 + Vec3(0.25, 0, 0)};
      const std::vector<Vec3> in{c0 + Vec3(0.25 - 1.0 / 1024, 0, 0)};
      const CollisionChecker ch(one);
      ++threshold_cases;
      ASSERT_EQ(ch.first_collision(r1, 0, KdTreeMap(at)), first_collision_brute_force(one, r1, 0, at));
      ASSERT_EQ(ch.first_collision(r1, 0, KdTreeMap(at)), -1);  // exactly at r_inf: valid
      ASSERT_EQ(ch.first_collision(r1, 0, KdTreeMap(in)), 0);
      threshold_exact_hits += ch.first_collision(r1, 0, KdTreeMap(in)) == 0;
    }
  }
  // Both answers occur often enough for the comparison to mean something.
  EXPECT_GT(collisions, 10000);
  EXPECT_LT(collisions, 90000);
  EXPECT_EQ(threshold_exact_hits, threshold_cases);
}
}  // namespace OMNIDWA_UNITY_ID
