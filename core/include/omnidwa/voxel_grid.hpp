#pragma once
// Voxelisation (paper section II-B): all points inside one voxel are replaced by their
// centroid. Voxel (i, j, k) covers [origin + i*size, origin + (i+1)*size) per axis.
#include <cstdint>
#include <vector>

#include "omnidwa/geometry.hpp"

namespace omnidwa {

struct VoxelKey {
  std::int64_t i = 0, j = 0, k = 0;
  bool operator==(const VoxelKey&) const = default;
  auto operator<=>(const VoxelKey&) const = default;
};

//! Key of the voxel holding p.
VoxelKey voxel_key(const Vec3& p, double voxel_size_m, const Vec3& origin_W = Vec3::Zero());

//! The centroid of the points in each occupied voxel, sorted by voxel key (i, then j,
//! then k) so the output is deterministic. Non-finite points are skipped.
std::vector<Vec3> voxelize(const std::vector<Vec3>& points, double voxel_size_m,
                           const Vec3& origin_W = Vec3::Zero());

}  // namespace omnidwa
