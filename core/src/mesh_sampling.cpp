#include "omnidwa/mesh_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace omnidwa {

double densification_bound(double spacing_m) { return spacing_m / std::sqrt(3.0); }

namespace {

// The recursive edge bisection of densify(), depth first: every leaf triangle (longest edge
// <= spacing) is handed to leaf(a, b, c); leaf returns false to stop early.
template <class Leaf>
void for_each_leaf(const TriangleMesh& mesh, double s2, Leaf&& leaf) {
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
  auto less = [](const Vec3& p, const Vec3& q) {
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    return p.z() < q.z();
  };
  std::sort(out.begin(), out.end(), less);
  out.erase(std::unique(out.begin(), out.end(), [](const Vec3& p, const Vec3& q) { return p == q; }),
            out.end());
  return out;
}

}  // namespace omnidwa
