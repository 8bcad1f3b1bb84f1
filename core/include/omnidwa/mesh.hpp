#pragma once
// A plain triangle mesh in the world frame (what an STL file holds once loaded).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "omnidwa/geometry.hpp"

namespace omnidwa {

struct TriangleMesh {
  std::vector<Vec3> vertices_W;
  std::vector<std::array<std::uint32_t, 3>> triangles;

  std::size_t size() const { return triangles.size(); }
  std::array<Vec3, 3> triangle(std::size_t i) const {
    const auto& t = triangles[i];
    return {vertices_W[t[0]], vertices_W[t[1]], vertices_W[t[2]]};
  }
  //! Appends `other` (vertices re-indexed).
  void append(const TriangleMesh& other);
  //! Axis-aligned bounds of the vertices; {+inf,-inf} when empty.
  std::array<Vec3, 2> bounds() const;
  //! Total surface area [m^2].
  double area() const;
};

//! True when the triangle's area is below 1e-12 * (longest edge)^2 (or it has a
//! repeated vertex): such a triangle has no surface to sample.
bool is_degenerate(const Vec3& a, const Vec3& b, const Vec3& c);

//! An axis-aligned box mesh (12 triangles, outward normals) centred at `center_W`
//! with full extents `size` [m], rotated by q_W_box about its centre.
TriangleMesh make_box(const Vec3& center_W, const Vec3& size, const Quat& q_W_box = Quat::Identity());

}  // namespace omnidwa
