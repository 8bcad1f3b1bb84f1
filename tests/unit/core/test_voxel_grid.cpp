#include <gtest/gtest.h>
#include <cmath>
#include <random>

#include "omnidwa/obstacle_map.hpp"
#include "omnidwa/voxel_grid.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {
// Grid points on the six faces of the unit cube [0,1]^3 at 0.1 m spacing: 11 x 11 per face,
// shared edges and corners once: 6*121 - 12*11 + 8 = 602 points.
std::vector<Vec3> cube_face_points() {
  std::vector<Vec3> pts;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j)
      for (int k = 0; k <= 10; ++k) {
        const bool surface = i == 0 || i == 10 || j == 0 || j == 10 || k == 0 || k == 10;
        if (surface) pts.emplace_back(0.1 * i, 0.1 * j, 0.1 * k);
      }
  return pts;
}
}  // namespace

TEST(VoxelGrid, CubeFacesOnePointPerVoxel) {
  const auto pts = cube_face_points();
  ASSERT_EQ(pts.size(), 602u);
  // Voxels of 0.1 m with the origin at -0.05: each point is the centre of its own voxel.
  const auto vox = voxelize(pts, 0.1, Vec3::Constant(-0.05));
  EXPECT_EQ(vox.size(), 602u);
}

TEST(VoxelGrid, CubeFacesAt0_2mCountsAndCentroids) {
  const auto pts = cube_face_points();
  // Voxels of 0.2 m, origin -0.05: per axis the coordinates group as {0, .1}, {.2, .3},
  // {.4, .5}, {.6, .7}, {.8, .9}, {1.0}: a 6x6x6 grid whose boundary layer is occupied:
  // 6^3 - 4^3 = 152 voxels.
  const auto vox = voxelize(pts, 0.2, Vec3::Constant(-0.05));
  ASSERT_EQ(vox.size(), 152u);
  // First voxel (0,0,0) holds the 7 surface points of {0, 0.1}^3 (all but (.1,.1,.1)):
  // each coordinate sums to 3 * 0.1 = 0.3 over 7 points -> centroid 0.3/7 = 0.0428571...
  EXPECT_NEAR(vox.front().x(), 0.3 / 7, 1e-15);
  EXPECT_NEAR(vox.front().y(), 0.3 / 7, 1e-15);
  EXPECT_NEAR(vox.front().z(), 0.3 / 7, 1e-15);
  // Last voxel (5,5,5) holds only the corner (1,1,1).
  EXPECT_NEAR((vox.back() - Vec3(1, 1, 1)).norm(), 0.0, 1e-15);
}

TEST(VoxelGrid, KeysUseFloorAndSkipNonFinite) {
  EXPECT_EQ(voxel_key(Vec3(-0.01, 0.0, 0.19), 0.1), (VoxelKey{-1, 0, 1}));
  std::vector<Vec3> pts{Vec3(0.01, 0.01, 0.01), Vec3(0.03, 0.05, 0.07),
                        Vec3(std::nan(""), 0, 0), Vec3(0.5, 0.5, 0.5)};
  const auto vox = voxelize(pts, 0.1);
  ASSERT_EQ(vox.size(), 2u);
  EXPECT_NEAR((vox[0] - Vec3(0.02, 0.03, 0.04)).norm(), 0.0, 1e-15);  // mean of the first two
}

TEST(VoxelGrid, RejectsBadVoxelSize) {
  EXPECT_THROW(voxelize({Vec3::Zero()}, 0.0), std::invalid_argument);
  EXPECT_THROW(voxelize({Vec3::Zero()}, std::nan("")), std::invalid_argument);
}

// Issue 16: the hash accumulator gives voxelize()'s centroids bit for bit (each voxel's points
// summed in index order), in key order, for clouds with long same-voxel runs (like neighbouring
// pixels) and scattered points, reused after clear() and across growth.
TEST(VoxelGrid, AccumulatorEqualsVoxelizeBitForBit) {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(-2, 2);
  VoxelAccumulator acc;
  for (int round = 0; round < 3; ++round) {
    std::vector<Vec3> pts;
    for (int i = 0; i < 20000 * (round + 1); ++i) {
      const Vec3 p(u(g), u(g), u(g));
      pts.push_back(p);
      if (i % 3 == 0) pts.push_back(p + Vec3(1e-4, 0, 0));  // same voxel, next index
    }
    const double v = 0.05 * (round + 1);
    const std::vector<Vec3> expected = voxelize(pts, v);
    acc.clear();
    for (const Vec3& p : pts) acc.add(voxel_key(p, v), p);
    const auto& cells = acc.sorted();
    ASSERT_EQ(cells.size(), expected.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      ASSERT_EQ(cells[c].sum / static_cast<double>(cells[c].count), expected[c]) << c;
      if (c > 0) ASSERT_LT(cells[c - 1].key, cells[c].key);
    }
  }
}

// accumulate_in_range (the vectorised steps 1-3 of UnknownObstacleMap::integrate): the same
// counts, keys and sums as the point-by-point filter, with non-finite points, points on the
// range limits, negative coordinates and a cloud that is not a multiple of the block size.
TEST(VoxelGrid, AccumulateInRangeEqualsThePointByPointFilter) {
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> u(-6, 6);
  std::vector<Vec3> cloud;
  for (int i = 0; i < 100003; ++i) cloud.push_back(Vec3(u(g), u(g), u(g)));
  cloud[5] = Vec3(NAN, 0, 0), cloud[77] = Vec3(0, INFINITY, 0), cloud[1000] = Vec3(0, 0, -INFINITY);
  const Vec3 o(0.5, -0.25, 1.0);
  cloud[9] = o + Vec3(2.0, 0, 0);  // exactly at range_max = 2 (kept: the bounds are inclusive)
  const double rmin2 = 0.3 * 0.3, rmax2 = 4.0 * 4.0, v = 0.1;
  VoxelAccumulator fast, slow;
  const InRangeCounts c = accumulate_in_range(cloud, o, rmin2, 2.0 * 2.0, v, fast);
  std::size_t nf = 0, out = 0;
  for (const Vec3& p : cloud) {
    if (!p.allFinite()) {
      ++nf;
      continue;
    }
    const double r2 = squared_distance(p, o);
    if (r2 < rmin2 || r2 > 2.0 * 2.0) {
      ++out;
      continue;
    }
    slow.add(voxel_key(p, v), p);
  }
  (void)rmax2;
  EXPECT_EQ(c.non_finite, 3u);
  EXPECT_EQ(c.non_finite, nf);
  EXPECT_EQ(c.out_of_range, out);
  const auto& a = fast.sorted();
  const auto& b = slow.sorted();
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 1000u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].key, b[k].key);
    ASSERT_EQ(a[k].sum, b[k].sum);
    ASSERT_EQ(a[k].count, b[k].count);
  }
}

// The keys come from p * (1 / s) with a division only near voxel boundaries, and runs of
// neighbouring points are summed in registers: both must give voxel_key()'s keys and add()'s
// sums bit for bit, on the boundaries themselves and in long runs (a depth frame's rows).
TEST(VoxelGrid, AccumulateInRangeKeysBoundariesAndRunsLikeVoxelKey) {
  for (const double v : {0.1, 0.05, 0.037, 0.25, 1.0 / 3.0}) {
    std::vector<Vec3> cloud;
    // Rows of a "depth frame": ~15 consecutive points per voxel along x, rows in y and z.
    for (int r = 0; r < 40; ++r)
      for (int c = 0; c < 600; ++c) cloud.push_back(Vec3(-3.0 + 0.007 * c, 1.0 + 0.011 * r, 0.5 + 0.003 * r));
    // Exact multiples of v and their neighbours one ulp away, near 0 and far out, both signs.
    for (int k = -300; k <= 300; k += 7)
      for (const double scale : {1.0, 100.0}) {
        const double b = k * scale * v;
        for (const double x : {b, std::nextafter(b, -INFINITY), std::nextafter(b, INFINITY)})
          cloud.push_back(Vec3(x, -x, 0.5 * x)), cloud.push_back(Vec3(0.3, x, x));
      }
    // A run beyond the packed key range (|key| >= 2^16): keys compared in full.
    for (int c = 0; c < 50; ++c) cloud.push_back(Vec3(7000.0 + 0.002 * c, -9000.0, 3.0 + 0.001 * (c / 10)));
    cloud.push_back(Vec3(-0.0, 0.0, -0.0));
    cloud.push_back(Vec3(1e-310, -1e-310, 0.0));  // subnormal coordinates
    VoxelAccumulator fast, slow;
    const InRangeCounts c = accumulate_in_range(cloud, Vec3::Zero(), 0.0, 1e12, v, fast);
    EXPECT_EQ(c.non_finite + c.out_of_range, 0u);
    for (const Vec3& p : cloud) slow.add(voxel_key(p, v), p);
    const auto& a = fast.sorted();
    const auto& b = slow.sorted();
    ASSERT_EQ(a.size(), b.size()) << "v = " << v;
    ASSERT_GT(a.size(), 500u);
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_EQ(a[k].key, b[k].key) << "v = " << v;
      ASSERT_EQ(a[k].sum, b[k].sum) << "v = " << v;
      ASSERT_EQ(a[k].count, b[k].count) << "v = " << v;
    }
  }
}
}  // namespace OMNIDWA_UNITY_ID
