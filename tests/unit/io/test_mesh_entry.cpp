// Mesh entries: pose and scale applied to the triangles, the implausible-size error (units),
// de-duplication, the JSON record, and the static map built from placed entries.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "omnidwa/io/json.hpp"
#include "omnidwa/io/map_cache.hpp"
#include "omnidwa/io/mesh_entry.hpp"
#include "omnidwa/io/mesh_io.hpp"
#include "omnidwa_test_support.hpp"

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace fs = std::filesystem;
using namespace omnidwa;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

void expect_near(const Vec3& a, const Vec3& b, double tol = 1e-9) {
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), tol) << "(" << a.transpose() << ") vs (" << b.transpose() << ")";
}

double signed_volume(const TriangleMesh& m) {
  double v = 0.0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    const auto t = m.triangle(i);
    v += t[0].dot(t[1].cross(t[2])) / 6.0;
  }
  return v;
}

std::string plausibility_error(const TriangleMesh& m, const io::MeshPlausibility& lim = {}) {
  try {
    io::check_mesh_plausible(m, "world.stl", lim);
  } catch (const io::MeshFileError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(MeshEntry, PoseAndScaleMoveTheTriangles) {
  omnidwa::test::ScopedTempDir tmp;
  const fs::path f = tmp / "box.stl";
  io::write_stl_binary(make_box(Vec3(0.5, 0.5, 0.5), Vec3(1, 1, 1)), f);  // [0, 1]^3
  io::MeshEntry e(f);
  EXPECT_TRUE(e.is_identity());
  e.scale = Vec3(2, 3, 4);
  e.T_W_M = Pose{Vec3(10, 0, 1), Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()))};  // yaw 90: x -> y, y -> -x
  EXPECT_FALSE(e.is_identity());
  const auto b = io::load_mesh_entry(e).bounds();
  expect_near(b[0], Vec3(10 - 3, 0, 1));
  expect_near(b[1], Vec3(10, 2, 5));
  // A mirroring scale keeps the normals outward.
  e.scale = Vec3(-1, 1, 1);
  EXPECT_GT(signed_volume(io::load_mesh_entry(e)), 0.0);
  e.scale = Vec3(0, 1, 1);
  EXPECT_THROW(io::load_mesh_entry(e), std::invalid_argument);
}

TEST(MeshEntry, ImplausibleSizeNamesTheExtentTheVoxelsAndTheUnit) {
  // A 15 x 10 x 3 m house drawn in millimetres.
  const TriangleMesh mm = make_box(Vec3::Zero(), Vec3(15000, 10000, 3000));
  EXPECT_THAT(plausibility_error(mm),
              AllOf(HasSubstr("world.stl: implausible mesh size: extent 15000 x 10000 x 3000 m"), HasSubstr("voxels of 0.1 m"),
                    HasSubstr("map.max_extent_m"), HasSubstr("millimetres, `scale: 0.001` makes it 15 x 10 x 3 m")));
  // The same house in centimetres: under the 2 km extent limit, but ~4.5e8 voxels.
  const TriangleMesh cm = make_box(Vec3::Zero(), Vec3(1500, 1000, 300));
  EXPECT_THAT(plausibility_error(cm), AllOf(HasSubstr("about 4.5e+08 voxels"), HasSubstr("map.max_points"),
                                            Not(HasSubstr("limit of 2000 m")),
                                            HasSubstr("centimetres, `scale: 0.01` makes it 15 x 10 x 3 m")));
  // In metres it passes; so does a large but real world when the limits say so.
  EXPECT_EQ(plausibility_error(make_box(Vec3::Zero(), Vec3(15, 10, 3))), "(no error)");
  io::MeshPlausibility big;
  big.max_extent_m = 20000;
  big.max_voxels = 1'000'000'000'000ull;
  EXPECT_EQ(plausibility_error(mm, big), "(no error)");
}

TEST(MeshEntry, UniqueEntriesAndKeyBytes) {
  io::MeshEntry a("/tmp/x.stl"), b("/tmp/x.stl"), c("/tmp/x.stl");
  c.T_W_M.p_W = Vec3(1, 0, 0);
  EXPECT_EQ(io::unique_mesh_entries({a, b, c}).size(), 2u);
  EXPECT_TRUE(io::mesh_entry_key_bytes(a).empty());  // identity entries keep the file-only cache key
  EXPECT_NE(io::mesh_entry_key_bytes(c), io::mesh_entry_key_bytes(a));
  io::MeshEntry s;
  s.shape = make_box(Vec3::Zero(), Vec3(1, 1, 1));
  s.name = "m::l::c";
  EXPECT_EQ(io::unique_mesh_entries({s, s}).size(), 2u);  // shapes are never merged
}

TEST(MeshEntry, JsonRoundTrip) {
  io::MeshEntry s;
  s.shape = make_box(Vec3::Zero(), Vec3(1, 2, 3));
  s.name = "house::walls::north";
  s.T_W_M = Pose{Vec3(1, 2, 3), Quat(Eigen::AngleAxisd(0.3, Vec3::UnitX()))};
  s.scale = Vec3(1, 1, 2);
  const io::Json j = io::Json::parse(io::mesh_entry_json(s).dump(), "test");
  const io::MeshEntry r = io::mesh_entry_from_json(j);
  EXPECT_EQ(r.name, s.name);
  EXPECT_TRUE(r.file.empty());
  const auto a = io::load_mesh_entry(s).bounds(), b = io::load_mesh_entry(r).bounds();
  expect_near(a[0], b[0], 1e-12);
  expect_near(a[1], b[1], 1e-12);
  // An old record with only "file" is the identity.
  const io::MeshEntry old = io::mesh_entry_from_json(io::Json::parse(R"({"file": "/a/b.stl"})", "old"));
  EXPECT_EQ(old.file, fs::path("/a/b.stl"));
  EXPECT_TRUE(old.is_identity());
}

TEST(MeshEntry, StaticMapFromPlacedEntries) {
  omnidwa::test::ScopedTempDir tmp;
  const fs::path f = tmp / "box.stl";
  io::write_stl_binary(make_box(Vec3::Zero(), Vec3(1, 1, 1)), f);
  io::StaticMapParams p;
  io::MapBuildInfo plain_info, entry_info, moved_info;
  const auto plain = io::build_static_map(std::vector<fs::path>{f}, p, {}, &plain_info);
  const auto same = io::build_static_map_entries(std::vector<io::MeshEntry>{io::MeshEntry(f)}, p, {}, &entry_info);
  EXPECT_EQ(plain, same);
  EXPECT_EQ(plain_info.key, entry_info.key);  // existing caches stay valid
  io::MeshEntry moved(f);
  moved.T_W_M.p_W = Vec3(5, 0, 0);
  const auto shifted = io::build_static_map_entries(std::vector<io::MeshEntry>{moved}, p, {}, &moved_info);
  EXPECT_NE(moved_info.key, plain_info.key);
  ASSERT_FALSE(shifted.empty());
  double min_x = 1e9, max_x = -1e9;
  for (const auto& q : shifted) min_x = std::min(min_x, q.x()), max_x = std::max(max_x, q.x());
  EXPECT_GE(min_x, 4.5 - 1e-9);  // voxel centroids of the box now at x in [4.5, 5.5]
  EXPECT_LT(min_x, 4.6);
  EXPECT_LE(max_x, 5.5 + 1e-9);
  EXPECT_GT(max_x, 5.4);
  // The mm mistake is refused before densification, naming the entry's file.
  io::MeshEntry huge(f);
  huge.scale = Vec3::Constant(10000);
  try {
    io::build_static_map_entries(std::vector<io::MeshEntry>{huge}, p, {});
    ADD_FAILURE() << "no error";
  } catch (const io::MeshFileError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr(f.string()), HasSubstr("implausible mesh size"), HasSubstr("scale: 0.001")));
  }
}
}  // namespace OMNIDWA_UNITY_ID
