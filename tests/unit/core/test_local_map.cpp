#include <gtest/gtest.h>

#include <chrono>
#include <random>
#include <thread>

#include "omnidwa/local_map.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {

TEST(LocalMap, KeepsPointsWithinRadiusAndRefreshesOnMotion) {
  std::vector<Vec3> pts;
  for (int i = -20; i <= 20; ++i) pts.emplace_back(0.5 * i, 0, 0);  // x = -10 .. 10 step 0.5
  LocalMap map(pts, {.radius_m = 2.0, .refresh_distance_m = 0.5});
  EXPECT_TRUE(map.update(Vec3::Zero()));
  // |x| < 2 strictly: x in {-1.5, ..., 1.5} -> 7 points.
  EXPECT_EQ(map.local().size(), 7u);
  EXPECT_FALSE(map.update(Vec3(0.4, 0, 0)));  // moved 0.4 <= 0.5: no rebuild
  EXPECT_EQ(map.rebuilds(), 1u);
  EXPECT_TRUE(map.update(Vec3(3.0, 0, 0)));  // x in {1.5, ..., 4.5} -> 7 points
  EXPECT_EQ(map.local().size(), 7u);
  EXPECT_NEAR(map.local().points().front().x(), 1.5, 0);
  EXPECT_EQ(map.rebuilds(), 2u);
}

// A background build is swapped in where the trajectory says (half the slack past the point it
// started), never when the thread happens to finish: the same updates give the same centres,
// whether the build is slow or fast (here: a first update long after the build finished).
TEST(LocalMap, BackgroundSwapPointDependsOnTheTrajectoryOnly) {
  std::vector<Vec3> pts;
  for (int i = -40; i <= 40; ++i) pts.emplace_back(0.5 * i, 0, 0);
  LocalMapParams lp{.radius_m = 3.0, .refresh_distance_m = 0.5};
  ASSERT_TRUE(lp.background);
  const auto centres = [&](bool pause) {
    LocalMap map(pts, lp);
    std::vector<double> c;
    for (int i = 0; i <= 40; ++i) {
      map.update(Vec3(0.05 * i, 0, 0));
      if (pause) std::this_thread::sleep_for(std::chrono::milliseconds(2));  // every build done by the next update
      c.push_back(map.center_W().x());
    }
    return c;
  };
  const auto fast = centres(false), slow = centres(true);
  EXPECT_EQ(fast, slow);
  // Started at x = 0.55 (moved > 0.5), swapped in at x = 0.8 (0.25 = slack / 2 later).
  EXPECT_DOUBLE_EQ(slow[15], 0.0);
  EXPECT_DOUBLE_EQ(slow[16], 0.55);
}

TEST(LocalMap, LocalQueriesEqualGlobalWithinExactReach) {
  std::mt19937_64 rng(5);
  std::vector<Vec3> pts;
  for (int i = 0; i < 5000; ++i) pts.push_back(test::random_vec(rng, -10, 10));
  LocalMap map(pts, {.radius_m = 4.0, .refresh_distance_m = 0.5});
  Vec3 p(0, 0, 0);
  map.update(p);
  for (int step = 0; step < 200; ++step) {
    p += test::random_vec(rng, -0.1, 0.1);
    map.update(p);
    // A query sphere centred within 1.5 m of the vehicle with radius 1.5 reaches at most
    // 3.0 <= exact_reach (3.5) from the vehicle: local and global must agree.
    const Vec3 q = p + test::random_vec(rng, -0.8, 0.8);
    const double r = 1.5 * std::uniform_real_distribution<double>(0, 1)(rng);
    ASSERT_EQ(map.local().any_closer_than(q, r), map.global().any_closer_than(q, r));
  }
}

TEST(LocalMap, RejectsBadParams) {
  EXPECT_THROW(LocalMap({}, {.radius_m = -1.0}), std::invalid_argument);
  EXPECT_THROW(LocalMap({}, {.radius_m = 1.0, .refresh_distance_m = 2.0}), std::invalid_argument);
}
}  // namespace OMNIDWA_UNITY_ID
