#include "omnidwa/triangle_voxeliser.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "omnidwa/voxel_grid.hpp"

namespace omnidwa {

namespace {

constexpr int kMaxPoly = 12;  // a triangle clipped by 6 planes has at most 9 vertices

// Clips poly (n vertices) to coordinate `axis` >= lo (sign +1) or <= hi (sign -1), in place.
int clip(Vec3* poly, int n, int axis, double bound, double sign, Vec3* tmp) {
  int m = 0;
  for (int a = 0; a < n; ++a) {
    const Vec3& p = poly[a];
    const Vec3& q = poly[(a + 1) % n];
    const double dp = sign * (p[axis] - bound), dq = sign * (q[axis] - bound);
    if (dp >= 0.0) tmp[m++] = p;
    if ((dp >= 0.0) != (dq >= 0.0)) {
      const double t = dp / (dp - dq);
      Vec3 x = p + t * (q - p);
      x[axis] = bound;  // exactly on the plane
      tmp[m++] = x;
    }
  }
  std::copy(tmp, tmp + m, poly);
  return m;
}

struct Piece {
  double area = 0.0;
  Vec3 centroid = Vec3::Zero();
};

// Area and area centroid of a planar polygon (fan from vertex 0).
Piece piece_of(const Vec3* poly, int n) {
  Piece pc;
  Vec3 weighted = Vec3::Zero();
  for (int a = 1; a + 1 < n; ++a) {
    const double A = 0.5 * (poly[a] - poly[0]).cross(poly[a + 1] - poly[0]).norm();
    pc.area += A;
    weighted += A * (poly[0] + poly[a] + poly[a + 1]) / 3.0;
  }
  if (pc.area > 0.0) pc.centroid = weighted / pc.area;
  return pc;
}

}  // namespace

std::vector<Vec3> voxelize_triangles(const std::vector<const TriangleMesh*>& meshes, double voxel_size_m,
                                     const Vec3& origin_W) {
  if (!(voxel_size_m > 0.0) || !std::isfinite(voxel_size_m))
    throw std::invalid_argument("voxelize_triangles: voxel_size_m must be finite and > 0");
  struct Tri {
    Vec3 a, b, c;
  };
  std::vector<Tri> tris;
  for (const TriangleMesh* m : meshes)
    for (std::size_t t = 0; t < m->size(); ++t) {
      const auto v = m->triangle(t);
      if (!is_degenerate(v[0], v[1], v[2])) tris.push_back({v[0], v[1], v[2]});
    }
  const double s = voxel_size_m;
  // Per thread: voxel -> (sum of area * centroid, sum of area); merged and sorted at the end.
  struct Acc {
    std::vector<std::pair<VoxelKey, std::array<double, 4>>> items;
  };
  tbb::enumerable_thread_specific<Acc> per_thread;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tris.size(), 64), [&](const tbb::blocked_range<std::size_t>& r) {
    Acc& acc = per_thread.local();
    Vec3 poly[kMaxPoly], tmp[kMaxPoly];
    for (std::size_t t = r.begin(); t != r.end(); ++t) {
      const Tri& T = tris[t];
      const Vec3 lo = T.a.cwiseMin(T.b).cwiseMin(T.c), hi = T.a.cwiseMax(T.b).cwiseMax(T.c);
      const VoxelKey k0 = voxel_key(lo, s, origin_W), k1 = voxel_key(hi, s, origin_W);
      for (std::int64_t i = k0.i; i <= k1.i; ++i)
        for (std::int64_t j = k0.j; j <= k1.j; ++j)
          for (std::int64_t k = k0.k; k <= k1.k; ++k) {
            const Vec3 b0 = origin_W + s * Vec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
            const Vec3 b1 = b0 + Vec3::Constant(s);
            poly[0] = T.a, poly[1] = T.b, poly[2] = T.c;
            int n = 3;
            // Only the planes between the triangle's own first and last voxel cut it: its
            // extreme vertices' keys say which voxels it reaches (voxel_key is monotone), so a
            // triangle within one voxel layer of an axis (e.g. lying in a voxel plane, where
            // origin + s i can be an ulp off the key's boundary) is never clipped on that axis.
            const std::int64_t idx[3] = {i, j, k}, first[3] = {k0.i, k0.j, k0.k}, last[3] = {k1.i, k1.j, k1.k};
            for (int ax = 0; ax < 3 && n >= 3; ++ax) {
              if (idx[ax] > first[ax]) n = clip(poly, n, ax, b0[ax], 1.0, tmp);
              if (n >= 3 && idx[ax] < last[ax]) n = clip(poly, n, ax, b1[ax], -1.0, tmp);
            }
            if (n < 3) continue;
            const Piece pc = piece_of(poly, n);
            if (!(pc.area > 0.0)) continue;
            acc.items.push_back({VoxelKey{i, j, k}, {pc.area * pc.centroid.x(), pc.area * pc.centroid.y(), pc.area * pc.centroid.z(), pc.area}});
          }
    }
  });
  // Merge: sort every piece by (key, area-weighted values) so the sums do not depend on the
  // split between threads, then sum per voxel.
  std::vector<std::pair<VoxelKey, std::array<double, 4>>> all;
  std::size_t total = 0;
  for (auto& a : per_thread) total += a.items.size();
  all.reserve(total);
  for (auto& a : per_thread) {
    all.insert(all.end(), a.items.begin(), a.items.end());
    std::vector<std::pair<VoxelKey, std::array<double, 4>>>().swap(a.items);  // freed as merged
  }
  std::sort(all.begin(), all.end());
  std::vector<Vec3> out;
  for (std::size_t a = 0; a < all.size();) {
    std::size_t b = a;
    double w[4] = {0, 0, 0, 0};
    for (; b < all.size() && all[b].first == all[a].first; ++b)
      for (int c = 0; c < 4; ++c) w[c] += all[b].second[static_cast<std::size_t>(c)];
    out.push_back(Vec3(w[0], w[1], w[2]) / w[3]);
    a = b;
  }
  return out;
}

}  // namespace omnidwa
