#include <gtest/gtest.h>

#include <random>

#include "omnidwa/mesh_sampling.hpp"
#include "omnidwa/obstacle_map.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;

TEST(MeshSampling, SmallTriangleKeepsItsVertices) {
  TriangleMesh m;
  m.vertices_W = {Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(0, 0.1, 0)};
  m.triangles = {{0, 1, 2}};
  // Longest edge 0.1414 <= 0.2: no bisection, the 3 vertices only.
  EXPECT_EQ(densify(m, 0.2).size(), 3u);
}

TEST(MeshSampling, OneBisection) {
  TriangleMesh m;
  m.vertices_W = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  m.triangles = {{0, 1, 2}};
  // Hypotenuse sqrt(2) = 1.414 > 1.2 >= 1: one split at (0.5, 0.5, 0) gives two triangles
  // with edges 1, 0.707, 0.707: 4 distinct points.
  const auto pts = densify(m, 1.2);
  ASSERT_EQ(pts.size(), 4u);
  EXPECT_NE(std::find(pts.begin(), pts.end(), Vec3(0.5, 0.5, 0)), pts.end());
}

TEST(MeshSampling, DegenerateTrianglesAreSkipped) {
  TriangleMesh m;
  m.vertices_W = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  m.triangles = {{0, 1, 2}, {0, 0, 1}};
  EXPECT_TRUE(densify(m, 0.1).empty());
}

TEST(MeshSampling, EveryEdgeBelowSpacingAndSharedEdgesDeduplicated) {
  const TriangleMesh cube = make_box(Vec3(0.5, 0.5, 0.5), Vec3(1, 1, 1));
  const auto pts = densify(cube, 0.3);
  // Distinct points only.
  auto sorted = pts;
  std::sort(sorted.begin(), sorted.end(), [](const Vec3& a, const Vec3& b) {
    return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
  });
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());
  for (const auto& p : pts) {
    // All on the cube surface: one coordinate is 0 or 1, the others in [0, 1].
    const bool on = (p.array() == 0.0).any() || (p.array() == 1.0).any();
    EXPECT_TRUE(on);
    EXPECT_TRUE((p.array() >= 0.0).all() && (p.array() <= 1.0).all());
  }
}

TEST(MeshSampling, BoundHoldsOnRandomSurfacePoints) {
  // A mesh with long thin and obtuse triangles as well as a box.
  TriangleMesh m = make_box(Vec3(0, 0, 0), Vec3(2.0, 0.3, 1.1), Quat(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized())));
  TriangleMesh sliver;
  sliver.vertices_W = {Vec3(3, 0, 0), Vec3(7, 0, 0), Vec3(5, 0.05, 0.3), Vec3(3, 2, 0)};
  sliver.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.append(sliver);
  for (double spacing : {0.05, 0.1, 0.17}) {
    const auto pts = densify(m, spacing);
    const KdTreeMap tree(pts);
    const double bound = densification_bound(spacing);
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(0, 1);
    // Area-weighted triangle choice.
    std::vector<double> areas;
    for (std::size_t t = 0; t < m.size(); ++t) {
      const auto v = m.triangle(t);
      areas.push_back(0.5 * (v[1] - v[0]).cross(v[2] - v[0]).norm());
    }
    std::discrete_distribution<std::size_t> pick(areas.begin(), areas.end());
    double worst = 0.0;
    for (int n = 0; n < 10000; ++n) {
      const auto v = m.triangle(pick(rng));
      double a = u(rng), b = u(rng);
      if (a + b > 1) a = 1 - a, b = 1 - b;
      const Vec3 x = v[0] + a * (v[1] - v[0]) + b * (v[2] - v[0]);
      worst = std::max(worst, std::sqrt(tree.nearest_squared(x)));
    }
    EXPECT_LE(worst, bound) << "spacing " << spacing;
    // The bound is not vacuous: the worst sampled distance is a good part of it.
    EXPECT_GT(worst, 0.25 * bound) << "spacing " << spacing;
  }
}
