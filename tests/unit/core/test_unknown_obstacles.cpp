#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "omnidwa/unknown_obstacles.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {
// These tests are about the paper's pipeline: one frame puts a voxel in O_u (phantom
// rejection by confirmation has its own tests, test_unknown_obstacles_confirm.cpp).
UnknownObstacleParams one_frame() {
  UnknownObstacleParams p;
  p.confirm_frames = 1;
  return p;
}
bool contains_text(const std::vector<std::string>& v, const std::string& s) {
  return std::any_of(v.begin(), v.end(), [&](const std::string& e) { return e.find(s) != std::string::npos; });
}
}  // namespace

TEST(UnknownObstacles, PointsNearTheStaticMapAreDroppedFarOnesKept) {
  UnknownObstacleMap map(one_frame());  // defaults: threshold 0.25 m, voxel 0.1 m
  BruteForceMap static_map({Vec3(2, 0, 0), Vec3(1, 5, 0)});
  // Each point is alone in its voxel, so its centroid is itself.
  //   a = (2.05, 0.05, 0.05): |a - (2,0,0)| = sqrt(3 * 0.05^2) = 0.0866 < 0.25 -> known, dropped
  //   b = (2.05, 1.05, 0.05): nearest static point 1.05 m away -> unknown, kept
  //   c = (1.25, 5, 0):       exactly 0.25 m from (1, 5, 0); eq. 1 rule is strict (<) -> kept
  const Vec3 a(2.05, 0.05, 0.05), b(2.05, 1.05, 0.05), c(1.25, 5, 0);
  const auto& s = map.integrate({a, b, c}, Vec3(0, 3, 0), 0.0, &static_map);
  EXPECT_EQ(s.status, IntegrateStatus::Ok);
  EXPECT_EQ(s.input_points, 3u);
  EXPECT_EQ(s.frame_voxels, 3u);
  EXPECT_EQ(s.dropped_static, 1u);
  EXPECT_EQ(s.kept, 2u);
  EXPECT_EQ(s.inserted, 2u);
  ASSERT_EQ(map.size(), 2u);
  // Key order: c's voxel (12, 50, 0) before b's (20, 10, 0).
  EXPECT_EQ(map.points()[0], c);
  EXPECT_EQ(map.points()[1], b);
  EXPECT_TRUE(map.query().any_closer_than(b, 1e-6));
  EXPECT_FALSE(map.query().any_closer_than(a, 0.05));
  // Without a static map nothing is rejected.
  UnknownObstacleMap map2(one_frame());
  EXPECT_EQ(map2.integrate({a, b, c}, Vec3(0, 3, 0), 0.0, nullptr).kept, 3u);
}

TEST(UnknownObstacles, OneCentroidPerVoxelOfTheFrame) {
  UnknownObstacleMap map(one_frame());
  // Voxel (10, 10, 10) = [1.0, 1.1)^3 holds three points; mean = (1.03, 1.04, 1.05).
  // (1.5, 1.0, 1.0) is alone in voxel (15, 10, 10).
  const std::vector<Vec3> cloud{Vec3(1.01, 1.02, 1.03), Vec3(1.5, 1.0, 1.0), Vec3(1.03, 1.04, 1.05),
                                Vec3(1.05, 1.06, 1.07)};
  const auto& s = map.integrate(cloud, Vec3::Zero(), 0.0, nullptr);
  EXPECT_EQ(s.frame_voxels, 2u);
  ASSERT_EQ(map.size(), 2u);
  EXPECT_NEAR((map.points()[0] - Vec3(1.03, 1.04, 1.05)).norm(), 0.0, 1e-14);
  EXPECT_EQ(map.points()[1], Vec3(1.5, 1.0, 1.0));
  EXPECT_EQ(map.voxels()[0].key, (VoxelKey{10, 10, 10}));
  // A later frame with one point in the first voxel replaces its centroid (latest wins).
  map.integrate({Vec3(1.09, 1.09, 1.09)}, Vec3::Zero(), 0.1, nullptr);
  ASSERT_EQ(map.size(), 2u);
  EXPECT_EQ(map.points()[0], Vec3(1.09, 1.09, 1.09));
  EXPECT_EQ(map.voxels()[0].stamp_s, 0.1);
  EXPECT_EQ(map.voxels()[1].stamp_s, 0.0);
}

TEST(UnknownObstacles, TtlExpiryAndRefresh) {
  UnknownObstacleParams ttl = one_frame();
  ttl.memory = ObstacleMemory::Ttl;  // the paper's policy (the default is Raycast)
  UnknownObstacleMap map(ttl);  // ttl 2 s: a voxel lives while now - stamp < 2
  const Vec3 A(1.05, 0.05, 0.05), B(2.05, 0.05, 0.05);
  map.integrate({A}, Vec3::Zero(), 0.0, nullptr);
  map.integrate({B}, Vec3::Zero(), 1.0, nullptr);
  EXPECT_EQ(map.size(), 2u);
  EXPECT_EQ(map.expire(1.9), 0u);  // A is 1.9 s old
  EXPECT_EQ(map.size(), 2u);
  EXPECT_EQ(map.expire(2.0), 1u);  // A is 2.0 s old -> removed
  ASSERT_EQ(map.size(), 1u);
  EXPECT_EQ(map.points()[0], B);
  EXPECT_EQ(map.expire(3.0), 1u);  // B is 2.0 s old
  EXPECT_TRUE(map.empty());
  EXPECT_EQ(map.query().size(), 0u);

  // Refresh: re-observing A at 1.5 s keeps it alive until 3.5 s.
  map.integrate({A}, Vec3::Zero(), 0.0, nullptr);
  const auto rev = map.revision();
  const auto& s = map.integrate({A}, Vec3::Zero(), 1.5, nullptr);
  EXPECT_EQ(s.refreshed, 1u);
  EXPECT_EQ(s.inserted, 0u);
  EXPECT_EQ(map.revision(), rev) << "a stamp-only refresh must not rebuild the KD-tree";
  EXPECT_EQ(map.expire(3.4), 0u);
  EXPECT_EQ(map.size(), 1u);
  EXPECT_EQ(map.expire(3.5), 1u);
  // integrate(stamp) first expires at stamp: a voxel from 0 s is gone at a frame at 2 s.
  map.integrate({A}, Vec3::Zero(), 0.0, nullptr);
  const auto& s2 = map.integrate({B}, Vec3::Zero(), 2.0, nullptr);
  EXPECT_EQ(s2.expired, 1u);
  ASSERT_EQ(map.size(), 1u);
  EXPECT_EQ(map.points()[0], B);
  // An older frame never rolls a stamp back.
  map.integrate({B + Vec3(0.01, 0, 0)}, Vec3::Zero(), 1.0, nullptr);
  EXPECT_EQ(map.voxels()[0].stamp_s, 2.0);
  EXPECT_EQ(map.points()[0], B);
}

TEST(UnknownObstacles, NonFiniteInputIsRejected) {
  UnknownObstacleMap map(one_frame());
  const double nan = std::nan(""), inf = INFINITY;
  const std::vector<Vec3> cloud{Vec3(1.05, 0.05, 0.05), Vec3(nan, 0, 0), Vec3(0, inf, 1), Vec3(2.05, 0.05, 0.05)};
  const auto& s = map.integrate(cloud, Vec3::Zero(), 0.0, nullptr);
  EXPECT_EQ(s.status, IntegrateStatus::Ok);
  EXPECT_EQ(s.dropped_non_finite, 2u);
  EXPECT_EQ(s.kept, 2u);
  EXPECT_EQ(map.size(), 2u);
  // A non-finite origin or stamp rejects the whole frame and changes nothing.
  EXPECT_EQ(map.integrate({Vec3(3.05, 0.05, 0.05)}, Vec3(nan, 0, 0), 1.0, nullptr).status,
            IntegrateStatus::InvalidInput);
  EXPECT_EQ(map.integrate({Vec3(3.05, 0.05, 0.05)}, Vec3::Zero(), inf, nullptr).status,
            IntegrateStatus::InvalidInput);
  EXPECT_EQ(map.integrate({Vec3(3.05, 0.05, 0.05)}, Vec3(1e12, 0, 0), 1.0, nullptr).status,
            IntegrateStatus::InvalidInput);
  EXPECT_EQ(map.size(), 2u);
  EXPECT_EQ(map.expire(nan), 0u);
  EXPECT_EQ(map.size(), 2u);
}

TEST(UnknownObstacles, RangeFilterFromTheSensorOrigin) {
  UnknownObstacleMap map(one_frame());  // [0.2, 5.0] m
  const Vec3 o(1, 1, 1);
  const std::vector<Vec3> cloud{o + Vec3(0.1, 0, 0),   // 0.1 m: too close
                                o + Vec3(0, 1.0, 0),   // 1 m: kept
                                o + Vec3(0, 0, 4.9),   // 4.9 m: kept
                                o + Vec3(-5.1, 0, 0),  // 5.1 m: too far
                                o + Vec3(3, 4, 0.1)};  // 5.001 m: too far
  const auto& s = map.integrate(cloud, o, 0.0, nullptr);
  EXPECT_EQ(s.dropped_range, 3u);
  EXPECT_EQ(s.kept, 2u);
  EXPECT_EQ(map.size(), 2u);
}

TEST(UnknownObstacles, CapacityEvictsTheOldestFirst) {
  UnknownObstacleParams p = one_frame();
  p.max_voxels = 3;
  UnknownObstacleMap map(p);
  map.integrate({Vec3(1.05, 0.05, 0.05), Vec3(2.05, 0.05, 0.05)}, Vec3::Zero(), 0.0, nullptr);
  const auto& s = map.integrate({Vec3(3.05, 0.05, 0.05), Vec3(4.05, 0.05, 0.05)}, Vec3::Zero(), 1.0, nullptr);
  // 4 voxels > 3: the oldest (stamp 0) with the lowest key, (10, 0, 0), goes.
  EXPECT_EQ(s.evicted, 1u);
  ASSERT_EQ(map.size(), 3u);
  EXPECT_EQ(map.points()[0], Vec3(2.05, 0.05, 0.05));
  EXPECT_EQ(map.points()[2], Vec3(4.05, 0.05, 0.05));
}

TEST(UnknownObstacles, OrderDoesNotDependOnTheCloudOrder) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  std::vector<Vec3> cloud;
  for (int i = 0; i < 500; ++i) cloud.emplace_back(u(rng), u(rng), u(rng));
  UnknownObstacleMap a, b;
  a.integrate(cloud, Vec3::Zero(), 0.0, nullptr);
  std::shuffle(cloud.begin(), cloud.end(), rng);
  b.integrate(cloud, Vec3::Zero(), 0.0, nullptr);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.voxels()[i].key, b.voxels()[i].key);
    EXPECT_NEAR((a.points()[i] - b.points()[i]).norm(), 0.0, 1e-12);
  }
  EXPECT_TRUE(std::is_sorted(a.voxels().begin(), a.voxels().end(),
                             [](const auto& x, const auto& y) { return x.key < y.key; }));
}

TEST(UnknownObstacles, ValidateNamesFieldAndValue) {
  UnknownObstacleParams p;
  EXPECT_TRUE(p.validate().empty());
  p.voxel_size_m = 0.0;
  p.ttl_s = -1.0;
  p.range_max_m = 0.1;  // < range_min_m = 0.2
  const auto e = p.validate();
  EXPECT_TRUE(contains_text(e, "voxel_size_m must be in [0.001, 10], got 0"));
  EXPECT_TRUE(contains_text(e, "ttl_s must be in (0, 1e+05], got -1"));
  EXPECT_TRUE(contains_text(e, "range_max_m must be >= range_min_m"));
  UnknownObstacleMap map(p);
  EXPECT_FALSE(map.problems().empty());
  EXPECT_EQ(map.integrate({Vec3(1, 0, 0)}, Vec3::Zero(), 0.0, nullptr).status, IntegrateStatus::InvalidInput);
  EXPECT_TRUE(map.empty());
}
}  // namespace OMNIDWA_UNITY_ID
