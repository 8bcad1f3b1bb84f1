#include "omnidwa/voxel_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "simd_clones.hpp"

namespace omnidwa {

namespace {
// static_cast<int64>(std::floor(x)) without the libm call (the baseline x86-64 target has no
// roundsd): truncate, then step down when that rounded up. The same value for every x whose
// floor fits in int64 (as the cast requires anyway).
inline std::int64_t floor_to_int(double x) {
  const auto t = static_cast<std::int64_t>(x);
  return static_cast<double>(t) > x ? t - 1 : t;
}
}  // namespace

VoxelKey voxel_key(const Vec3& p, double voxel_size_m, const Vec3& origin_W) {
  const Vec3 r = (p - origin_W) / voxel_size_m;
  return {floor_to_int(r.x()), floor_to_int(r.y()), floor_to_int(r.z())};
}

namespace {
inline std::uint64_t hash_key(const VoxelKey& k) {
  std::uint64_t h = static_cast<std::uint64_t>(k.i) * 0x9E3779B97F4A7C15ULL;
  h ^= static_cast<std::uint64_t>(k.j) * 0xC2B2AE3D27D4EB4FULL;
  h ^= static_cast<std::uint64_t>(k.k) * 0x165667B19E3779F9ULL;
  return h ^ (h >> 29);
}
}  // namespace

void VoxelAccumulator::clear() {
  cells_.clear();
  std::fill(table_.begin(), table_.end(), 0u);
}

std::size_t VoxelAccumulator::slot_of(const VoxelKey& key) const {
  const std::size_t mask = table_.size() - 1;
  std::size_t s = hash_key(key) & mask;
  while (table_[s] != 0 && !(cells_[table_[s] - 1].key == key)) s = (s + 1) & mask;
  return s;
}

void VoxelAccumulator::grow() {
  table_.assign(std::max<std::size_t>(1024, 2 * table_.size()), 0u);
  for (std::size_t c = 0; c < cells_.size(); ++c) table_[slot_of(cells_[c].key)] = static_cast<std::uint32_t>(c + 1);
}

void VoxelAccumulator::add(const VoxelKey& key, const Vec3& p) {
  if (!cells_.empty() && cells_[last_].key == key) {
    cells_[last_].sum += p;
    ++cells_[last_].count;
    return;
  }
  if (2 * (cells_.size() + 1) > table_.size()) grow();
  const std::size_t s = slot_of(key);
  if (table_[s] == 0) {
    cells_.push_back({key, Vec3::Zero(), 0});
    table_[s] = static_cast<std::uint32_t>(cells_.size());
  }
  last_ = table_[s] - 1;
  cells_[last_].sum += p;
  ++cells_[last_].count;
}

const std::vector<VoxelAccumulator::Cell>& VoxelAccumulator::sorted() {
  std::sort(cells_.begin(), cells_.end(), [](const Cell& a, const Cell& b) { return a.key < b.key; });
  // The table's indices no longer match: rebuild it (cheap next to the sort).
  std::fill(table_.begin(), table_.end(), 0u);
  for (std::size_t c = 0; c < cells_.size(); ++c) table_[slot_of(cells_[c].key)] = static_cast<std::uint32_t>(c + 1);
  last_ = 0;
  return cells_;
}

namespace {

constexpr std::size_t kBlock = 256;

// Per point of a block: 0 non-finite, 1 out of range, 2 kept; the kept points' keys as doubles
// (floor of p / s per axis: integers, exact). Vectorised (the AVX2 clone floors with vroundpd).
OMNIDWA_SIMD_CLONES void classify_block(const double* xyz, std::size_t n, double ox, double oy, double oz, double rmin2,
                                        double rmax2, double s, unsigned char* flag, double* kx, double* ky, double* kz) {
  for (std::size_t j = 0; j < n; ++j) {
    const double x = xyz[3 * j], y = xyz[3 * j + 1], z = xyz[3 * j + 2];
    const bool finite = (x - x) == 0.0 && (y - y) == 0.0 && (z - z) == 0.0;
    const double dx = x - ox, dy = y - oy, dz = z - oz;
    const double r2 = dx * dx + dy * dy + dz * dz;  // squared_distance(p, origin)
    const bool in = !(r2 < rmin2 || r2 > rmax2);
    flag[j] = finite ? (in ? 2 : 1) : 0;
    kx[j] = std::floor((x - 0.0) / s), ky[j] = std::floor((y - 0.0) / s), kz[j] = std::floor((z - 0.0) / s);
  }
}

}  // namespace

InRangeCounts accumulate_in_range(const std::vector<Vec3>& cloud_W, const Vec3& origin_W, double rmin2, double rmax2,
                                  double voxel_size_m, VoxelAccumulator& acc) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 is three packed doubles");
  InRangeCounts counts;
  alignas(64) double kx[kBlock], ky[kBlock], kz[kBlock];
  unsigned char flag[kBlock];
  const double* xyz = cloud_W.empty() ? nullptr : cloud_W.front().data();
  for (std::size_t b0 = 0; b0 < cloud_W.size(); b0 += kBlock) {
    const std::size_t n = std::min(kBlock, cloud_W.size() - b0);
    classify_block(xyz + 3 * b0, n, origin_W.x(), origin_W.y(), origin_W.z(), rmin2, rmax2, voxel_size_m, flag, kx, ky, kz);
    for (std::size_t j = 0; j < n; ++j) {
      if (flag[j] != 2) {
        ++(flag[j] == 0 ? counts.non_finite : counts.out_of_range);
        continue;
      }
      acc.add({static_cast<std::int64_t>(kx[j]), static_cast<std::int64_t>(ky[j]), static_cast<std::int64_t>(kz[j])},
              cloud_W[b0 + j]);
    }
  }
  return counts;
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
