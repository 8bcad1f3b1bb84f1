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

//! Per-voxel sums of points, in O(points) (issue 16: a 640 x 480 depth frame into O_u), with
//! an open-addressing hash that keeps its capacity (no allocation once grown). Each voxel's sum
//! is accumulated in the order add() is called, so adding a cloud's points in index order gives
//! every voxel the same sum, bit for bit, as summing its points in index order after a sort by
//! (key, index). Consecutive points in the same voxel (neighbouring pixels) skip the hash.
class VoxelAccumulator {
 public:
  struct Cell {
    VoxelKey key;
    Vec3 sum = Vec3::Zero();
    std::size_t count = 0;
  };
  void clear();  //!< forgets every voxel (keeps the capacity)
  void add(const VoxelKey& key, const Vec3& p);
  //! The index of key's cell, inserted empty if new. Indices are stable until sorted() or
  //! clear(); references to cells are not (insertion). Points in pixel order meet their voxels
  //! in runs, and a run ends mostly in the voxel that followed the same one last time (the next
  //! voxel of the row, as in the row above): the previous cell and that successor are tried
  //! before the hash.
  std::size_t find_or_insert(const VoxelKey& key) {
    if (!cells_.empty()) {
      if (cells_[last_].key == key) return last_;
      const std::uint32_t h = next_[last_];
      if (h != kNone && cells_[h].key == key) return last_ = h;
    }
    return find_or_insert_hashed(key);
  }
  Cell& cell(std::size_t index) { return cells_[index]; }
  std::size_t size() const { return cells_.size(); }
  //! The voxels sorted by key (sorts them in place; add() after it starts a new order).
  const std::vector<Cell>& sorted();

 private:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  std::size_t find_or_insert_hashed(const VoxelKey& key);
  std::size_t slot_of(const VoxelKey& key) const;
  void grow();
  std::vector<Cell> cells_;
  std::vector<std::uint32_t> next_;   // per cell: the cell met after it last time, or kNone
  std::vector<std::uint32_t> table_;  // cell index + 1; 0 = empty; size a power of 2
  std::size_t last_ = 0;              // the cell of the previous add() (if cells_ is not empty)
};

//! What accumulate_in_range() did.
struct InRangeCounts {
  std::size_t non_finite = 0;    //!< points with a non-finite coordinate
  std::size_t out_of_range = 0;  //!< finite points with r2 < rmin2 or r2 > rmax2
};

//! Steps 1-3 of UnknownObstacleMap::integrate for a whole cloud, vectorised in blocks: drops the
//! non-finite points and those whose squared_distance(p, origin_W) is < rmin2 or > rmax2, and
//! adds every other point, in index order, to `acc` under voxel_key(p, voxel_size_m) (grid
//! origin 0): the same keys and sums as calling add() point by point.
InRangeCounts accumulate_in_range(const std::vector<Vec3>& cloud_W, const Vec3& origin_W, double rmin2, double rmax2,
                                  double voxel_size_m, VoxelAccumulator& acc);

//! The centroid of the points in each occupied voxel, sorted by voxel key (i, then j,
//! then k) so the output is deterministic. Non-finite points are skipped.
std::vector<Vec3> voxelize(const std::vector<Vec3>& points, double voxel_size_m,
                           const Vec3& origin_W = Vec3::Zero());

}  // namespace omnidwa
