#include <gtest/gtest.h>

#include <random>
#include <set>
#include <tuple>

#include "omnidwa/mesh_sampling.hpp"
#include "omnidwa/triangle_voxeliser.hpp"
#include "omnidwa/voxel_grid.hpp"
#include "omnidwa/obstacle_map.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {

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

// Issue 16: the streamed build (slab by slab, in parallel) gives the paper's map bit for bit:
// voxelize() of the concatenated densify() outputs, in the same order, and the same densified
// count, for several meshes (boxes, random triangles, a degenerate one, triangles spanning many
// slabs, shared vertices on slab boundaries), slab widths, voxel origins and sizes.
TEST(MeshSampling, StreamedBuildEqualsDensifyThenVoxelize) {
  std::mt19937_64 g(16);
  std::uniform_real_distribution<double> u(-3, 3);
  TriangleMesh random;
  for (int t = 0; t < 40; ++t) {
    const auto base = static_cast<std::uint32_t>(random.vertices_W.size());
    for (int k = 0; k < 3; ++k) random.vertices_W.push_back(Vec3(u(g), u(g), 0.5 * u(g)));
    random.triangles.push_back({base, base + 1, base + 2});
  }
  random.vertices_W.push_back(Vec3(1, 1, 1));  // a degenerate triangle (repeated vertex)
  const auto d = static_cast<std::uint32_t>(random.vertices_W.size() - 1);
  random.triangles.push_back({d, d, 0});
  const TriangleMesh box = make_box(Vec3(0.3, -0.2, 1.0), Vec3(2.0, 1.0, 2.0), Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ())));
  TriangleMesh floor;  // two triangles 8 m long: they cross every slab; x = 0.4 is a slab boundary below
  floor.vertices_W = {Vec3(-4, -1, 0), Vec3(4, -1, 0), Vec3(4, 1, 0), Vec3(-4, 1, 0)};
  floor.triangles = {{0, 1, 2}, {0, 2, 3}};
  const std::vector<const TriangleMesh*> meshes{&random, &box, &floor};
  for (const auto& [spacing, voxel, origin] : {std::tuple{0.1, 0.2, Vec3::Zero().eval()}, std::tuple{0.05, 0.1, Vec3(0.03, -0.2, 0.7)},
                                               std::tuple{0.2, 0.05, Vec3::Zero().eval()}}) {
    std::vector<Vec3> all;
    std::size_t densified = 0;
    for (const TriangleMesh* m : meshes) {
      const auto pts = densify(*m, spacing);
      densified += pts.size();
      all.insert(all.end(), pts.begin(), pts.end());
    }
    const std::vector<Vec3> expected = voxelize(all, voxel, origin);
    ASSERT_GT(expected.size(), 1000u);
    for (int slab : {1, 3, 16, 1000}) {
      std::size_t n = 0;
      const std::vector<Vec3> got = densify_and_voxelize(meshes, spacing, voxel, origin, &n, slab);
      ASSERT_EQ(got.size(), expected.size()) << spacing << " " << slab;
      for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], expected[i]) << i << " slab " << slab;  // bit for bit
      EXPECT_EQ(n, densified) << slab;
    }
  }
  EXPECT_TRUE(densify_and_voxelize({}, 0.1, 0.1).empty());
  EXPECT_THROW(densify_and_voxelize(meshes, 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(densify_and_voxelize(meshes, 0.1, -1.0), std::invalid_argument);
  EXPECT_THROW(densify_and_voxelize(meshes, 0.1, 0.1, Vec3::Zero(), nullptr, 0), std::invalid_argument);
}

// Issue 16: the voxels straight from triangles against the paper's densified set (the
// difference documented in triangle_voxeliser.hpp): every paper voxel missing from the
// triangle set holds its densified points only on its boundary faces (no surface area inside);
// every extra voxel touches a paper voxel (26-neighbourhood: the surface there is within
// s / sqrt(3) of a densified vertex); each point lies in its own voxel; sorted by key.
TEST(MeshSampling, TriangleVoxelsMatchTheDensifiedSet) {
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(-2, 2);
  TriangleMesh random;
  for (int t = 0; t < 30; ++t) {
    const auto base = static_cast<std::uint32_t>(random.vertices_W.size());
    for (int k = 0; k < 3; ++k) random.vertices_W.push_back(Vec3(u(g), u(g), u(g)));
    random.triangles.push_back({base, base + 1, base + 2});
  }
  // A box whose faces lie on voxel planes (x = 0, 1, ...), and a rotated one.
  const TriangleMesh aligned = make_box(Vec3(1.0, 1.0, 1.0), Vec3(2.0, 2.0, 2.0));
  const TriangleMesh rotated = make_box(Vec3(0.2, 0.1, 0.3), Vec3(1.3, 0.7, 0.9), Quat(Eigen::AngleAxisd(0.4, Vec3(1, 1, 0).normalized())));
  const double spacing = 0.02, v = 0.1;
  for (const TriangleMesh* m : std::vector<const TriangleMesh*>{&random, &aligned, &rotated}) {
    const std::vector<Vec3> dense = densify(*m, spacing);
    std::set<std::tuple<std::int64_t, std::int64_t, std::int64_t>> paper, tri;
    auto key = [&](const Vec3& p) {
      const VoxelKey k = voxel_key(p, v);
      return std::tuple{k.i, k.j, k.k};
    };
    for (const Vec3& p : dense) paper.insert(key(p));
    const std::vector<Vec3> pts = voxelize_triangles({m}, v);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      tri.insert(key(pts[i]));
      if (i > 0) ASSERT_LT(voxel_key(pts[i - 1], v), voxel_key(pts[i], v));
    }
    ASSERT_EQ(tri.size(), pts.size());
    std::size_t missing = 0, extra = 0;
    for (const auto& k : paper)
      if (!tri.count(k)) {
        ++missing;
        for (const Vec3& p : dense) {
          if (key(p) != k) continue;
          const Vec3 f = p / v - Vec3(static_cast<double>(std::get<0>(k)), static_cast<double>(std::get<1>(k)),
                                      static_cast<double>(std::get<2>(k)));  // in [0, 1)^3
          EXPECT_LT(std::min({f.x(), f.y(), f.z(), 1 - f.x(), 1 - f.y(), 1 - f.z()}), 1e-9);
        }
      }
    for (const auto& [i, j, k] : tri)
      if (!paper.count({i, j, k})) {
        ++extra;
        bool touches = false;
        for (int a = -1; a <= 1; ++a)
          for (int b = -1; b <= 1; ++b)
            for (int c = -1; c <= 1; ++c) touches |= paper.count({i + a, j + b, k + c}) > 0;
        EXPECT_TRUE(touches);
      }
    // The sets nearly agree: at most 10 % of the voxels differ.
    EXPECT_LE(missing + extra, paper.size() / 10) << missing << " missing, " << extra << " extra of " << paper.size();
  }
  EXPECT_THROW(voxelize_triangles({&random}, 0.0), std::invalid_argument);
}
}  // namespace OMNIDWA_UNITY_ID
