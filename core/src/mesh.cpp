#include "omnidwa/mesh.hpp"

#include <limits>

namespace omnidwa {

void TriangleMesh::append(const TriangleMesh& other) {
  const auto base = static_cast<std::uint32_t>(vertices_W.size());
  vertices_W.insert(vertices_W.end(), other.vertices_W.begin(), other.vertices_W.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

std::array<Vec3, 2> TriangleMesh::bounds() const {
  const double inf = std::numeric_limits<double>::infinity();
  std::array<Vec3, 2> b{Vec3::Constant(inf), Vec3::Constant(-inf)};
  for (const auto& v : vertices_W) {
    b[0] = b[0].cwiseMin(v);
    b[1] = b[1].cwiseMax(v);
  }
  return b;
}

double TriangleMesh::area() const {
  double a = 0.0;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const auto t = triangle(i);
    a += 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm();
  }
  return a;
}

bool is_degenerate(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double e = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  if (e == 0.0) return true;
  const double twice_area = (b - a).cross(c - a).norm();
  return 0.5 * twice_area < 1e-12 * e;
}

TriangleMesh make_box(const Vec3& center_W, const Vec3& size, const Quat& q_W_box) {
  TriangleMesh m;
  const Vec3 h = 0.5 * size;
  for (int i = 0; i < 8; ++i) {
    const Vec3 local((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
    m.vertices_W.push_back(center_W + q_W_box * local);
  }
  // Two triangles per face, counter-clockwise seen from outside.
  m.triangles = {{0, 2, 1}, {1, 2, 3},   // -z
                 {4, 5, 6}, {5, 7, 6},   // +z
                 {0, 1, 4}, {1, 5, 4},   // -y
                 {2, 6, 3}, {3, 6, 7},   // +y
                 {0, 4, 2}, {2, 4, 6},   // -x
                 {1, 3, 5}, {3, 7, 5}};  // +x
  return m;
}

}  // namespace omnidwa
