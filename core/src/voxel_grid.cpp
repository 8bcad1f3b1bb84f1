#include "omnidwa/voxel_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace omnidwa {

VoxelKey voxel_key(const Vec3& p, double voxel_size_m, const Vec3& origin_W) {
  const Vec3 r = (p - origin_W) / voxel_size_m;
  return {static_cast<std::int64_t>(std::floor(r.x())), static_cast<std::int64_t>(std::floor(r.y())),
          static_cast<std::int64_t>(std::floor(r.z()))};
}

std::vector<Vec3> voxelize(const std::vector<Vec3>& points, double voxel_size_m, const Vec3& origin_W) {
  if (!(voxel_size_m > 0.0) || !std::isfinite(voxel_size_m))
    throw std::invalid_argument("voxelize: voxel_size_m must be finite and > 0");
  std::vector<std::pair<VoxelKey, std::size_t>> keyed;
  keyed.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].allFinite()) keyed.emplace_back(voxel_key(points[i], voxel_size_m, origin_W), i);
  // Stable order: by key, then by input index, so sums are accumulated deterministically.
  std::sort(keyed.begin(), keyed.end());
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < keyed.size();) {
    std::size_t j = i;
    Vec3 sum = Vec3::Zero();
    while (j < keyed.size() && keyed[j].first == keyed[i].first) sum += points[keyed[j++].second];
    out.push_back(sum / static_cast<double>(j - i));
    i = j;
  }
  return out;
}

}  // namespace omnidwa
