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
  next_.clear();
  last_ = 0;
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

std::size_t VoxelAccumulator::find_or_insert_hashed(const VoxelKey& key) {
  const bool had = !cells_.empty();  // then last_ is a cell, and key is not its key
  if (2 * (cells_.size() + 1) > table_.size()) grow();
  const std::size_t s = slot_of(key);
  if (table_[s] == 0) {
    cells_.push_back({key, Vec3::Zero(), 0});
    next_.push_back(kNone);
    table_[s] = static_cast<std::uint32_t>(cells_.size());
  }
  const std::size_t c = table_[s] - 1;
  if (had) next_[last_] = static_cast<std::uint32_t>(c);
  last_ = c;
  return c;
}

void VoxelAccumulator::add(const VoxelKey& key, const Vec3& p) {
  Cell& c = cells_[find_or_insert(key)];
  c.sum += p;
  ++c.count;
}

const std::vector<VoxelAccumulator::Cell>& VoxelAccumulator::sorted() {
  std::sort(cells_.begin(), cells_.end(), [](const Cell& a, const Cell& b) { return a.key < b.key; });
  // The table's indices no longer match: rebuild it (cheap next to the sort).
  std::fill(table_.begin(), table_.end(), 0u);
  for (std::size_t c = 0; c < cells_.size(); ++c) table_[slot_of(cells_[c].key)] = static_cast<std::uint32_t>(c + 1);
  std::fill(next_.begin(), next_.end(), kNone);
  last_ = 0;
  return cells_;
}

namespace {

constexpr std::size_t kBlock = 256;

// Per point of a block: 0 non-finite, 1 out of range, 2 kept, 3 kept but its key needs the
// division; the keys as doubles (integers, exact). voxel_key() floors p / s; here p * (1 / s) is
// floored instead (a multiply, not a division: the division was most of this function), which
// differs from p / s by at most 3.4e-16 |p / s|, so the two floors can differ only when p * (1 / s)
// lies within that of an integer. Such points (and any whose product is not finite) get flag 3
// and are keyed by the division in the caller: every key is voxel_key()'s. Vectorised (the AVX2
// clone floors with vroundpd).
OMNIDWA_SIMD_CLONES void classify_block(const double* xyz, std::size_t n, double ox, double oy, double oz, double rmin2,
                                        double rmax2, double s, double* flag, double* kx, double* ky, double* kz) {
  const double inv = 1.0 / s;
  for (std::size_t j = 0; j < n; ++j) {
    const double x = xyz[3 * j], y = xyz[3 * j + 1], z = xyz[3 * j + 2];
    const bool finite = ((x - x) == 0.0) & ((y - y) == 0.0) & ((z - z) == 0.0);
    const double dx = x - ox, dy = y - oy, dz = z - oz;
    const double r2 = dx * dx + dy * dy + dz * dz;  // squared_distance(p, origin)
    const bool in = !((r2 < rmin2) | (r2 > rmax2));
    const double qx = x * inv, qy = y * inv, qz = z * inv;
    const double fx = std::floor(qx), fy = std::floor(qy), fz = std::floor(qz);
    // The fraction q - floor(q) at least t = 1e-12 (1 + |q|) from 0 and 1 (far above the
    // 3.4e-16 |q| bound): |frac - 1/2| <= 1/2 - t. False for NaN and inf too. Bitwise &, and
    // the flag as a double, so the loop stays in double lanes, branch-free.
    const bool clear = (std::fabs(qx - fx - 0.5) <= 0.5 - 1e-12 * (1.0 + std::fabs(qx))) &
                       (std::fabs(qy - fy - 0.5) <= 0.5 - 1e-12 * (1.0 + std::fabs(qy))) &
                       (std::fabs(qz - fz - 0.5) <= 0.5 - 1e-12 * (1.0 + std::fabs(qz)));
    flag[j] = finite ? (in ? (clear ? 2.0 : 3.0) : 1.0) : 0.0;
    kx[j] = fx, ky[j] = fy, kz[j] = fz;
  }
}

}  // namespace

InRangeCounts accumulate_in_range(const std::vector<Vec3>& cloud_W, const Vec3& origin_W, double rmin2, double rmax2,
                                  double voxel_size_m, VoxelAccumulator& acc) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 is three packed doubles");
  InRangeCounts counts;
  alignas(64) double kx[kBlock], ky[kBlock], kz[kBlock], flag[kBlock];
  const double* xyz = cloud_W.empty() ? nullptr : cloud_W.front().data();
  // The open run: consecutive kept points in one voxel (neighbouring pixels) are summed in
  // registers, starting from the cell's sum, in index order: the same additions as add(), so
  // the same bits, without a hash lookup or a store per point.
  bool open = false;
  std::size_t cur = 0, cnt = 0;
  double ckx = 0, cky = 0, ckz = 0, sx = 0, sy = 0, sz = 0;
  auto flush = [&] {
    if (!open) return;
    VoxelAccumulator::Cell& c = acc.cell(cur);
    c.sum = Vec3(sx, sy, sz);
    c.count = cnt;
  };
  for (std::size_t b0 = 0; b0 < cloud_W.size(); b0 += kBlock) {
    const std::size_t n = std::min(kBlock, cloud_W.size() - b0);
    classify_block(xyz + 3 * b0, n, origin_W.x(), origin_W.y(), origin_W.z(), rmin2, rmax2, voxel_size_m, flag, kx, ky, kz);
    for (std::size_t j = 0; j < n; ++j) {
      if (flag[j] < 2.0) {
        ++(flag[j] == 0.0 ? counts.non_finite : counts.out_of_range);
        continue;
      }
      const double* p = xyz + 3 * (b0 + j);
      if (flag[j] == 3.0) {  // keyed by the division, as voxel_key()
        kx[j] = std::floor((p[0] - 0.0) / voxel_size_m), ky[j] = std::floor((p[1] - 0.0) / voxel_size_m),
        kz[j] = std::floor((p[2] - 0.0) / voxel_size_m);
      }
      if (!(open && kx[j] == ckx && ky[j] == cky && kz[j] == ckz)) {
        flush();
        cur = acc.find_or_insert(
            {static_cast<std::int64_t>(kx[j]), static_cast<std::int64_t>(ky[j]), static_cast<std::int64_t>(kz[j])});
        const VoxelAccumulator::Cell& c = acc.cell(cur);
        sx = c.sum.x(), sy = c.sum.y(), sz = c.sum.z(), cnt = c.count;
        ckx = kx[j], cky = ky[j], ckz = kz[j];
        open = true;
      }
      sx += p[0], sy += p[1], sz += p[2];
      ++cnt;
    }
  }
  flush();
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
