#include "omnidwa/mesh_sampling.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "omnidwa/voxel_grid.hpp"

namespace omnidwa {

double densification_bound(double spacing_m) { return spacing_m / std::sqrt(3.0); }

namespace {

// The recursive edge bisection of densify(), depth first: every leaf triangle (longest edge
// <= spacing) is handed to leaf(a, b, c); leaf returns false to stop early. A sub-triangle
// for which visit(a, b, c) is false is not bisected further (none of its leaves is handed on).
template <class Leaf, class Visit>
void for_each_leaf(const TriangleMesh& mesh, double s2, Leaf&& leaf, Visit&& visit) {
  struct Tri {
    Vec3 a, b, c;
  };
  std::vector<Tri> stack;  // at most one entry per bisection level
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    const auto v = mesh.triangle(t);
    if (is_degenerate(v[0], v[1], v[2])) continue;
    stack.push_back({v[0], v[1], v[2]});
    while (!stack.empty()) {
      Tri tri = stack.back();
      stack.pop_back();
      if (!visit(tri.a, tri.b, tri.c)) continue;
      const double ab = (tri.b - tri.a).squaredNorm();
      const double bc = (tri.c - tri.b).squaredNorm();
      const double ca = (tri.a - tri.c).squaredNorm();
      if (std::max({ab, bc, ca}) <= s2) {
        if (!leaf(tri.a, tri.b, tri.c)) return;
        continue;
      }
      // Bisect the longest edge: rotate so that it is (a, b), split at its midpoint m.
      if (bc >= ab && bc >= ca) tri = {tri.b, tri.c, tri.a};
      else if (ca >= ab && ca >= bc) tri = {tri.c, tri.a, tri.b};
      const Vec3 m = 0.5 * (tri.a + tri.b);
      stack.push_back({tri.a, m, tri.c});
      stack.push_back({m, tri.b, tri.c});
    }
  }
}

template <class Leaf>
void for_each_leaf(const TriangleMesh& mesh, double s2, Leaf&& leaf) {
  for_each_leaf(mesh, s2, leaf, [](const Vec3&, const Vec3&, const Vec3&) { return true; });
}

bool lex_less(const Vec3& p, const Vec3& q) {
  if (p.x() != q.x()) return p.x() < q.x();
  if (p.y() != q.y()) return p.y() < q.y();
  return p.z() < q.z();
}

}  // namespace

std::size_t densified_point_count(const TriangleMesh& mesh, double spacing_m, std::size_t limit) {
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m))
    throw std::invalid_argument("densified_point_count: spacing_m must be finite and > 0");
  std::size_t count = 0;
  for_each_leaf(mesh, spacing_m * spacing_m, [&](const Vec3&, const Vec3&, const Vec3&) {
    count += 3;
    return count <= limit;
  });
  return count > limit ? limit + 1 : count;
}

std::vector<Vec3> densify(const TriangleMesh& mesh, double spacing_m) {
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m))
    throw std::invalid_argument("densify: spacing_m must be finite and > 0");
  std::vector<Vec3> out;
  for_each_leaf(mesh, spacing_m * spacing_m, [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    out.push_back(a);
    out.push_back(b);
    out.push_back(c);
    return true;
  });
  std::sort(out.begin(), out.end(), lex_less);
  out.erase(std::unique(out.begin(), out.end(), [](const Vec3& p, const Vec3& q) { return p == q; }),
            out.end());
  return out;
}

std::vector<Vec3> densify_and_voxelize(const std::vector<const TriangleMesh*>& meshes, double spacing_m, double voxel_size_m,
                                       const Vec3& origin_W, std::size_t* densified_points, int slab_voxels) {
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m))
    throw std::invalid_argument("densify_and_voxelize: spacing_m must be finite and > 0");
  if (!(voxel_size_m > 0.0) || !std::isfinite(voxel_size_m))
    throw std::invalid_argument("densify_and_voxelize: voxel_size_m must be finite and > 0");
  if (slab_voxels < 1) throw std::invalid_argument("densify_and_voxelize: slab_voxels must be >= 1");
  // The slabs: ranges of slab_voxels voxel columns i (voxel_key's first index, so a point's
  // slab is where voxelize() puts it); a sub-triangle whose vertices' i range misses the slab
  // holds no point of it (every bisection midpoint lies between its end points).
  auto key_i = [&](double x) { return static_cast<std::int64_t>(std::floor((x - origin_W.x()) / voxel_size_m)); };
  std::int64_t i_lo = 0, i_hi = -1;
  bool any = false;
  for (const TriangleMesh* m : meshes)
    for (const Vec3& v : m->vertices_W) {
      const std::int64_t i = key_i(v.x());
      i_lo = any ? std::min(i_lo, i) : i, i_hi = any ? std::max(i_hi, i) : i;
      any = true;
    }
  if (densified_points) *densified_points = 0;
  if (!any) return {};
  const std::int64_t W = slab_voxels;
  const std::size_t slabs = static_cast<std::size_t>((i_hi - i_lo) / W + 1);
  std::vector<std::vector<Vec3>> out(slabs);
  std::vector<std::size_t> counts(slabs, 0);
  const double s2 = spacing_m * spacing_m;
  tbb::parallel_for(std::size_t{0}, slabs, [&](std::size_t k) {
    const std::int64_t a = i_lo + static_cast<std::int64_t>(k) * W, b = a + W;  // [a, b)
    std::vector<Vec3> pts;
    VoxelAccumulator acc;
    for (const TriangleMesh* m : meshes) {
      pts.clear();
      auto in_slab = [&](const Vec3& p) {
        const std::int64_t i = key_i(p.x());
        return i >= a && i < b;
      };
      for_each_leaf(
          *m, s2,
          [&](const Vec3& p, const Vec3& q, const Vec3& r) {
            for (const Vec3* v : {&p, &q, &r})
              if (in_slab(*v)) pts.push_back(*v);
            return true;
          },
          [&](const Vec3& p, const Vec3& q, const Vec3& r) {
            const double x0 = std::min({p.x(), q.x(), r.x()}), x1 = std::max({p.x(), q.x(), r.x()});
            return key_i(x1) >= a && key_i(x0) < b;
          });
      // densify()'s order and duplicates rule, restricted to the slab.
      std::sort(pts.begin(), pts.end(), lex_less);
      pts.erase(std::unique(pts.begin(), pts.end(), [](const Vec3& p, const Vec3& q) { return p == q; }), pts.end());
      counts[k] += pts.size();
      for (const Vec3& p : pts) acc.add(voxel_key(p, voxel_size_m, origin_W), p);
    }
    for (const auto& cell : acc.sorted()) out[k].push_back(cell.sum / static_cast<double>(cell.count));
  });
  std::vector<Vec3> voxels;
  std::size_t n = 0;
  for (const auto& o : out) n += o.size();
  voxels.reserve(n);
  for (std::size_t k = 0; k < slabs; ++k) {
    voxels.insert(voxels.end(), out[k].begin(), out[k].end());
    if (densified_points) *densified_points += counts[k];
  }
  return voxels;
}

}  // namespace omnidwa
