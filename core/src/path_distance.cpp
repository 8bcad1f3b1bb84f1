#include "omnidwa/path_distance.hpp"

#include <cmath>
#include <limits>

namespace omnidwa {

void PathDistanceGrid::build(const GlobalPath& path, std::size_t first, std::size_t last, const Vec3& center,
                             double half_extent, double cell) {
  path_ = &path;
  first_ = first;
  last_ = std::max(first, std::min(last, path.segment_count()));
  cell_ = cell;
  inv_cell_ = 1.0 / cell;
  n_ = std::max(1, static_cast<int>(std::ceil(2.0 * half_extent / cell)));
  lo_ = center - Vec3::Constant(0.5 * n_ * cell);
  half_diag_ = 0.5 * std::sqrt(3.0) * cell * (1.0 + 1e-12) + 1e-12;
  const std::size_t cells = static_cast<std::size_t>(n_) * n_ * n_;
  const std::size_t segs = last_ - first_;
  if (d_center_.capacity() < cells) d_center_.reserve(2 * cells), cand_begin_.reserve(2 * cells + 1);
  d_center_.resize(cells);
  cand_begin_.resize(cells + 1);
  cand_.clear();
  // Worst case every segment is a candidate everywhere: reserving it once means later
  // cycles never allocate (a few hundred kB for the default window and grid).
  // Growing by 2x absorbs the window's length changing by a few segments from cycle to cycle.
  if (cand_.capacity() < cells * segs) cand_.reserve(2 * cells * segs);
  if (scratch_.capacity() < segs) scratch_.reserve(2 * segs), segs_.reserve(2 * segs);
  scratch_.resize(segs);
  segs_.resize(segs);
  for (std::size_t s = 0; s < segs; ++s) {
    const Vec3& a = path.waypoints()[first_ + s].p_W;
    const Vec3 ab = path.waypoints()[first_ + s + 1].p_W - a;
    segs_[s] = {a, ab, ab.squaredNorm()};
  }
  // Two levels: a coarse grid of 3 x 3 x 3 cells over all segments, then each fine cell from
  // its coarse cell's candidates. Every point of a fine cell lies in its coarse cell, so its
  // nearest segment is a coarse candidate: the fine centre's distance and the fine candidates
  // (the segments with dist(centre, s) <= d_c + 2 h that can be nearest anywhere in the cell)
  // are the same as from all segments.
  constexpr int kF = 3;
  const int nc = (n_ + kF - 1) / kF;
  const double coarse_band = 2.0 * half_diag_ * kF;
  const std::size_t coarse_cells = static_cast<std::size_t>(nc) * nc * nc;
  if (coarse_begin_.capacity() < coarse_cells + 1) coarse_begin_.reserve(2 * coarse_cells + 1);
  coarse_begin_.resize(coarse_cells + 1);
  coarse_cand_.clear();
  if (coarse_cand_.capacity() < coarse_begin_.size() * segs) coarse_cand_.reserve(2 * coarse_begin_.size() * segs);
  std::size_t cc = 0;
  for (int iz = 0; iz < nc; ++iz)
    for (int iy = 0; iy < nc; ++iy)
      for (int ix = 0; ix < nc; ++ix, ++cc) {
        const Vec3 x = lo_ + (cell * kF) * Vec3(ix + 0.5, iy + 0.5, iz + 0.5);
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t s = 0; s < segs; ++s) {
          scratch_[s] = std::sqrt(segment_squared_distance(segs_[s].a, segs_[s].ab, segs_[s].l2, x));
          best = std::min(best, scratch_[s]);
        }
        coarse_begin_[cc] = static_cast<std::uint32_t>(coarse_cand_.size());
        const double band = best + coarse_band;
        for (std::size_t s = 0; s < segs; ++s)
          if (scratch_[s] <= band) coarse_cand_.push_back(static_cast<std::uint32_t>(s));
      }
  coarse_begin_[cc] = static_cast<std::uint32_t>(coarse_cand_.size());
  std::size_t c = 0;
  for (int iz = 0; iz < n_; ++iz)
    for (int iy = 0; iy < n_; ++iy)
      for (int ix = 0; ix < n_; ++ix, ++c) {
        const Vec3 x = lo_ + cell * Vec3(ix + 0.5, iy + 0.5, iz + 0.5);
        const std::size_t co = (static_cast<std::size_t>(iz / kF) * nc + iy / kF) * nc + ix / kF;
        const std::uint32_t b = coarse_begin_[co], e = coarse_begin_[co + 1];
        double best = std::numeric_limits<double>::infinity();
        for (std::uint32_t k = b; k < e; ++k) {
          const Segment& sg = segs_[coarse_cand_[k]];
          scratch_[k - b] = std::sqrt(segment_squared_distance(sg.a, sg.ab, sg.l2, x));
          best = std::min(best, scratch_[k - b]);
        }
        d_center_[c] = best;
        cand_begin_[c] = static_cast<std::uint32_t>(cand_.size());
        const double band = best + 2.0 * half_diag_;
        for (std::uint32_t k = b; k < e; ++k)
          if (scratch_[k - b] <= band) cand_.push_back(coarse_cand_[k]);
      }
  cand_begin_[cells] = static_cast<std::uint32_t>(cand_.size());
}

int PathDistanceGrid::cell_index(const Vec3& p, Vec3* center) const {
  const Vec3 f = (p - lo_) * inv_cell_;
  if (!(f.x() >= 0 && f.y() >= 0 && f.z() >= 0 && f.x() < n_ && f.y() < n_ && f.z() < n_)) return -1;
  const int ix = static_cast<int>(f.x()), iy = static_cast<int>(f.y()), iz = static_cast<int>(f.z());
  if (center) *center = lo_ + cell_ * Vec3(ix + 0.5, iy + 0.5, iz + 0.5);
  return (iz * n_ + iy) * n_ + ix;
}

double PathDistanceGrid::brute(const Vec3& p) const { return std::sqrt(squared_distance_in_cell(p, -1)); }

double PathDistanceGrid::squared_distance_in_cell(const Vec3& p, int c) const {
  double best = std::numeric_limits<double>::infinity();
  if (c < 0) {
    for (const Segment& s : segs_) best = std::min(best, segment_squared_distance(s.a, s.ab, s.l2, p));
    return best;
  }
  for (std::uint32_t k = cand_begin_[c]; k < cand_begin_[c + 1]; ++k) {
    const Segment& s = segs_[cand_[k]];
    best = std::min(best, segment_squared_distance(s.a, s.ab, s.l2, p));
  }
  return best;
}

double PathDistanceGrid::distance(const Vec3& p) const { return std::sqrt(squared_distance_in_cell(p, cell_index(p, nullptr))); }

int PathDistanceGrid::locate(const Vec3& p, double* lower) const {
  Vec3 x;
  const int c = cell_index(p, &x);
  // 1-Lipschitz: d(p) >= d(x) - |p - x|; the margin covers rounding.
  *lower = c < 0 ? -std::numeric_limits<double>::infinity() : d_center_[c] - (p - x).norm() - 1e-9;
  return c;
}

double PathDistanceGrid::lower_bound(const Vec3& p) const {
  double lb;
  locate(p, &lb);
  return lb;
}

void PathSegmentBlocks::build(const GlobalPath& path, std::size_t first, std::size_t last) {
  segs_.clear();
  blocks_.clear();
  last = std::max(first, std::min(last, path.segment_count()));
  // Growing by 2x absorbs the window's length changing from cycle to cycle (no allocation then).
  const std::size_t n = last - first;
  if (segs_.capacity() < n) segs_.reserve(2 * n), blocks_.reserve(2 * n / kBlock + 2);
  for (std::size_t s = first; s < last; ++s) {
    // The same expressions as segment_squared_distance(path, s, p).
    const Vec3& a = path.waypoints()[s].p_W;
    const Vec3 ab = path.waypoints()[s + 1].p_W - a;
    segs_.push_back({a, ab, ab.squaredNorm()});
  }
  for (std::size_t b = 0; b < segs_.size(); b += kBlock) {
    const std::size_t e = std::min(segs_.size(), b + kBlock);
    Vec3 lo = segs_[b].a, hi = lo;
    for (std::size_t s = b; s < e; ++s) {
      const Vec3 q = segs_[s].a + segs_[s].ab;
      lo = lo.cwiseMin(segs_[s].a).cwiseMin(q);
      hi = hi.cwiseMax(segs_[s].a).cwiseMax(q);
    }
    const Vec3 c = 0.5 * (lo + hi);
    double r = 0.0;
    for (std::size_t s = b; s < e; ++s) r = std::max({r, (segs_[s].a - c).norm(), (segs_[s].a + segs_[s].ab - c).norm()});
    blocks_.push_back({c, r * (1.0 + 1e-12) + 1e-12, static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(e)});
  }
}

double PathSegmentBlocks::cost(const RolloutBatch& r, std::size_t i) const {
  double best2 = std::numeric_limits<double>::infinity(), best = best2;
  for (std::size_t k = 0; k < r.poses_per_rollout; ++k) {
    const Vec3 p = r.position(i, k);
    for (const Block& b : blocks_) {
      const double reach = (b.r + best) * (1.0 + 1e-12) + 1e-12;  // skip test with a rounding margin
      if ((p - b.c).squaredNorm() >= reach * reach) continue;
      for (std::uint32_t s = b.begin; s < b.end; ++s) {
        const double d2 = segment_squared_distance(segs_[s].a, segs_[s].ab, segs_[s].l2, p);
        if (d2 < best2) best2 = d2, best = std::sqrt(d2);
      }
    }
  }
  return std::sqrt(best2);
}

}  // namespace omnidwa
