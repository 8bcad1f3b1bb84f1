#pragma once
// Exact, fast distance from points to a window of path segments, for C_path (eq. 4).
// A grid over the region the rollouts can reach stores, per cell, the exact distance d_c from
// the cell centre to the window and the candidate segments that can be nearest to ANY point
// of the cell: those with dist(centre, s) <= d_c + 2 h (h = half the cell diagonal). For p in
// the cell, the nearest segment s* satisfies dist(c, s*) <= dist(p, s*) + h <= dist(p, s_c) + h
// <= d_c + 2 h, so it is a candidate and min over the candidates is the exact distance, bit
// for bit the same double as the brute-force minimum over the whole window. The grid also gives
// the lower bound d_c - |p - c| used to skip poses that cannot lower a running minimum.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "omnidwa/global_path.hpp"
#include "omnidwa/rollout.hpp"

namespace omnidwa {

//! The distance C_path (eq. 4) is made of: the squared distance from p to the segment a + u ab,
//! u in [0, 1], l2 = |ab|^2 (a zero-length segment is the point a). Every C_path evaluation
//! (the plain window loop, the grid, its build) uses exactly this expression, so they agree
//! bit for bit; C_path = sqrt(min d^2) = min d (sqrt is monotonic and correctly rounded).
inline double segment_squared_distance(const Vec3& a, const Vec3& ab, double l2, const Vec3& p) {
  const Vec3 ap = p - a;
  const double u = l2 > 0.0 ? std::clamp(ap.dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (ap - u * ab).squaredNorm();
}
//! The same for segment i of `path` (ab and l2 computed with the same expressions).
inline double segment_squared_distance(const GlobalPath& path, std::size_t i, const Vec3& p) {
  const Vec3& a = path.waypoints()[i].p_W;
  const Vec3 ab = path.waypoints()[i + 1].p_W - a;
  return segment_squared_distance(a, ab, ab.squaredNorm(), p);
}

class PathDistanceGrid {
 public:
  //! Rebuilds for segments [first, last) of `path` over the box center +- half_extent.
  //! Reuses its buffers: no allocation once they are large enough.
  void build(const GlobalPath& path, std::size_t first, std::size_t last, const Vec3& center_W,
             double half_extent_m, double cell_m);

  //! Exact distance from p to the window (brute force outside the box).
  double distance(const Vec3& p_W) const;
  //! Squared distance(p), from the candidates of cell c (-1: every segment of the window).
  double squared_distance_in_cell(const Vec3& p_W, int cell) const;
  //! A lower bound of distance(p) (never above it); -inf outside the box.
  double lower_bound(const Vec3& p_W) const;
  //! Cell of p (-1 outside the box) and the lower bound d_c - |p - x_c| (-inf outside).
  int locate(const Vec3& p_W, double* lower) const;
  bool valid() const { return path_ != nullptr; }

 private:
  int cell_index(const Vec3& p, Vec3* center) const;
  double brute(const Vec3& p) const;

  const GlobalPath* path_ = nullptr;
  std::size_t first_ = 0, last_ = 0;
  Vec3 lo_ = Vec3::Zero();
  double cell_ = 0.25, inv_cell_ = 4.0, half_diag_ = 0.0;
  int n_ = 0;
  struct Segment {
    Vec3 a, ab;
    double l2;
  };
  std::vector<Segment> segs_;               // the window [first, last), local indices
  std::vector<double> d_center_;
  std::vector<std::uint32_t> cand_begin_;  // per cell, offsets into cand_
  std::vector<std::uint32_t> cand_;  // local segment indices
  std::vector<std::uint32_t> coarse_begin_, coarse_cand_;  // the build's coarse level
  std::vector<double> scratch_;
};

//! Exact C_path for a few rollouts, without the grid's build cost: the window's segments in
//! blocks of kBlock consecutive ones, each block with a ball (centre c, radius r) holding all of
//! its endpoints, hence all of its segments. For each position p and the running minimum
//! distance m over the rollout, a block with |p - c| >= r + m is skipped (its segments are all
//! at least m away); the others' segments are measured with segment_squared_distance. The
//! minimum is over the same doubles as the plain window loop minus values that cannot be below
//! it, so the result is the same double. Build: O(segments), no allocation once large enough.
class PathSegmentBlocks {
 public:
  static constexpr std::size_t kBlock = 4;
  void build(const GlobalPath& path, std::size_t first, std::size_t last);
  //! = cost_path(r, i, path, first, last) bit for bit (cost_terms.hpp); needs a non-empty window.
  double cost(const RolloutBatch& r, std::size_t i) const;
  bool empty() const { return segs_.empty(); }

 private:
  struct Segment {
    Vec3 a, ab;
    double l2;
  };
  struct Block {
    Vec3 c;
    double r;
    std::uint32_t begin, end;
  };
  std::vector<Segment> segs_;
  std::vector<Block> blocks_;
};

}  // namespace omnidwa
