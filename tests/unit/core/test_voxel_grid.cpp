#include <gtest/gtest.h>

#include "omnidwa/voxel_grid.hpp"

using namespace omnidwa;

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
