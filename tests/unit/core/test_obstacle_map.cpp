#include <gtest/gtest.h>

#include <random>

#include "omnidwa/obstacle_map.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {

TEST(ObstacleMap, BoundaryIsNotACollision) {
  // A point at exactly r (dyadic numbers, so the distance is exact): not closer than r.
  const std::vector<Vec3> pts{Vec3(0.5, 0, 0)};
  BruteForceMap brute(pts);
  KdTreeMap tree(pts);
  EXPECT_FALSE(brute.any_closer_than(Vec3::Zero(), 0.5));
  EXPECT_FALSE(tree.any_closer_than(Vec3::Zero(), 0.5));
  EXPECT_TRUE(brute.any_closer_than(Vec3::Zero(), std::nextafter(0.5, 1.0)));
  EXPECT_TRUE(tree.any_closer_than(Vec3::Zero(), std::nextafter(0.5, 1.0)));
}

TEST(ObstacleMap, EmptyMapHasNoNeighbours) {
  KdTreeMap tree({});
  EXPECT_FALSE(tree.any_closer_than(Vec3::Zero(), 100.0));
  EXPECT_TRUE(std::isinf(tree.nearest_squared(Vec3::Zero())));
}

TEST(ObstacleMap, KdTreeEqualsBruteForce) {
  std::mt19937_64 rng(3);
  for (int world = 0; world < 20; ++world) {
    std::vector<Vec3> pts;
    const int n = 1 + world * 37;
    for (int i = 0; i < n; ++i) pts.push_back(test::random_vec(rng, -3, 3));
    BruteForceMap brute(pts);
    KdTreeMap tree(pts);
    for (int q = 0; q < 500; ++q) {
      const Vec3 p = test::random_vec(rng, -4, 4);
      const double r = std::uniform_real_distribution<double>(0.01, 2.0)(rng);
      ASSERT_EQ(tree.any_closer_than(p, r), brute.any_closer_than(p, r));
      std::size_t ib = 0, it = 0;
      EXPECT_EQ(tree.nearest_squared(p, &it), brute.nearest_squared(p, &ib));
      int cb = 0, ct = 0;
      brute.for_each_within(p, r, [&](const Vec3&) { ++cb; });
      tree.for_each_within(p, r, [&](const Vec3&) { ++ct; });
      EXPECT_EQ(cb, ct);
    }
  }
}
}  // namespace OMNIDWA_UNITY_ID
