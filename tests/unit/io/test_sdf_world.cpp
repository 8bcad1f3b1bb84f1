// Gazebo SDF worlds: scenarios/gazebo/house.sdf (our own test world) read with libsdformat,
// every collision placed by its nested poses; unknown/skip models, model:// search, errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "omnidwa/io/sdf_world.hpp"
#include "omnidwa_test_support.hpp"

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace fs = std::filesystem;
using namespace omnidwa;
using ::testing::AllOf;
using ::testing::HasSubstr;

namespace {

const fs::path kDir = fs::path(OMNIDWA_SOURCE_DIR) / "scenarios/gazebo";

io::SdfWorldOptions house_options() {
  io::SdfWorldOptions o;
  o.model_paths = {kDir / "models"};
  o.use_environment = false;
  return o;
}

const io::MeshEntry& find(const std::vector<io::MeshEntry>& v, const std::string& name) {
  const auto it = std::find_if(v.begin(), v.end(), [&](const io::MeshEntry& e) { return e.name == name; });
  if (it == v.end()) throw std::runtime_error("no entry " + name);
  return *it;
}

std::array<Vec3, 2> bounds_of(const io::MeshEntry& e) { return io::load_mesh_entry(e).bounds(); }

void expect_near(const Vec3& a, const Vec3& b, double tol = 1e-6) {
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), tol) << "(" << a.transpose() << ") vs (" << b.transpose() << ")";
}

std::string error_of(const fs::path& file, const io::SdfWorldOptions& o) {
  try {
    io::load_sdf_world(file, o);
  } catch (const io::SdfWorldError& e) {
    return e.what();
  }
  return "(no error)";
}

// Signed volume of a closed mesh (> 0 when its normals point outward).
double signed_volume(const TriangleMesh& m) {
  double v = 0.0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    const auto t = m.triangle(i);
    v += t[0].dot(t[1].cross(t[2])) / 6.0;
  }
  return v;
}

fs::path write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(SdfWorld, HouseCollisionsArePlacedByTheirNestedPoses) {
  const io::SdfWorld w = io::load_sdf_world(kDir / "house.sdf", house_options());
  EXPECT_EQ(w.world_name, "omnidwa_house");
  // plane + 2 long walls + 3 west + 3 east (nested models) + pillar + 5 shelf boxes + crate + loose box
  EXPECT_EQ(w.known.size(), 17u);
  EXPECT_TRUE(w.unknown.empty());
  EXPECT_THAT(w.models, ::testing::ElementsAre("ground_plane", "house", "house::west_wall", "house::east_wall", "pillar",
                                               "shelf", "loose_box"));
  // model (6, 0, 0) -> nested model (-4.1, 0, 0) -> collision (0, -1.95, 1.5): a 0.2 x 2.1 x 3 jamb
  const auto jamb = bounds_of(find(w.known, "house::west_wall::link::jamb_south"));
  expect_near(jamb[0], Vec3(1.8, -3.0, 0.0));
  expect_near(jamb[1], Vec3(2.0, -0.9, 3.0));
  // The east wall is turned 180 deg about z and its link is raised 0.5 m: jamb_a (y = -1.95 in
  // the link) lands at y = +1.95, its centre at z = 0.5 + 1.0.
  const auto east = bounds_of(find(w.known, "house::east_wall::link::jamb_a"));
  expect_near(east[0], Vec3(10.0, 0.9, 0.0));
  expect_near(east[1], Vec3(10.2, 3.0, 3.0));
  const auto lintel = bounds_of(find(w.known, "house::east_wall::link::lintel"));
  expect_near(lintel[0], Vec3(10.0, -0.9, 2.4));
  expect_near(lintel[1], Vec3(10.2, 0.9, 3.0));
  // The crate: <include> pose (6.5, -2.6, 0, yaw 90 deg) -> collision pose (-0.2, 0.1, 1.8) ->
  // a COLLADA box of 40 x 60 x 30 *centimetres*, Z_UP, from its origin.
  const auto crate = bounds_of(find(w.known, "shelf::frame::crate"));
  expect_near(crate[0], Vec3(5.8, -2.8, 1.8), 1e-5);
  expect_near(crate[1], Vec3(6.4, -2.4, 2.1), 1e-5);
  // The pillar: a circumscribed 24-gon prism of radius 0.2, 3 m long, centred at (6, 0, 1.5).
  const auto pillar = bounds_of(find(w.known, "pillar::link::collision"));
  EXPECT_NEAR(pillar[0].z(), 0.0, 1e-9);
  EXPECT_NEAR(pillar[1].z(), 3.0, 1e-9);
  EXPECT_GE(pillar[1].x(), 6.2);
  EXPECT_LE(pillar[1].x(), 6.2 / std::cos(kPi / 24) + 1e-9);
  // The plane: a square of plane_size_m (20 m by default) around the model's origin (6, 0, 0).
  const auto plane = bounds_of(find(w.known, "ground_plane::link::collision"));
  expect_near(plane[0], Vec3(-4.0, -10.0, 0.0));
  expect_near(plane[1], Vec3(16.0, 10.0, 0.0));
}

TEST(SdfWorld, UnknownAndSkippedModelsAndPlaneSize) {
  io::SdfWorldOptions o = house_options();
  o.unknown_models = {"loose_box"};
  o.skip_models = {"shelf"};
  o.plane_size_m = 16.0;
  const io::SdfWorld w = io::load_sdf_world(kDir / "house.sdf", o);
  ASSERT_EQ(w.unknown.size(), 1u);
  EXPECT_EQ(w.unknown[0].name, "loose_box::link::collision");
  EXPECT_EQ(w.known.size(), 17u - 1u - 6u);
  for (const auto& e : w.known) EXPECT_EQ(e.name.rfind("shelf::", 0), std::string::npos) << e.name;
  const auto plane = bounds_of(find(w.known, "ground_plane::link::collision"));
  EXPECT_NEAR(plane[0].x(), -2.0, 1e-9);
  EXPECT_NEAR(plane[1].y(), 8.0, 1e-9);
}

TEST(SdfWorld, NamedErrors) {
  io::SdfWorldOptions none = house_options();
  none.model_paths.clear();
  EXPECT_THAT(error_of(kDir / "house.sdf", none),
              AllOf(HasSubstr("house.sdf"), HasSubstr("model://omnidwa_shelf"), HasSubstr("model search path")));
  io::SdfWorldOptions typo = house_options();
  typo.unknown_models = {"loose_bx"};
  EXPECT_THAT(error_of(kDir / "house.sdf", typo),
              AllOf(HasSubstr("unknown_models names no model"), HasSubstr("loose_bx"), HasSubstr("loose_box")));
  EXPECT_THAT(error_of(kDir / "missing.sdf", house_options()), HasSubstr("missing.sdf: cannot open"));

  omnidwa::test::ScopedTempDir tmp;
  const auto mesh_world = write(tmp / "mesh.sdf", R"(<sdf version="1.7"><world name="w"><model name="m"><static>true</static>
    <link name="l"><collision name="c"><geometry><mesh><uri>model://nowhere/meshes/a.stl</uri></mesh></geometry></collision></link>
    </model></world></sdf>)");
  EXPECT_THAT(error_of(mesh_world, house_options()),
              AllOf(HasSubstr("m::l::c"), HasSubstr("model://nowhere/meshes/a.stl"), HasSubstr("not found"),
                    HasSubstr((kDir / "models").string())));
  const auto heightmap = write(tmp / "hm.sdf", R"(<sdf version="1.7"><world name="w"><model name="terrain"><static>true</static>
    <link name="l"><collision name="c"><geometry><heightmap><uri>h.png</uri><size>10 10 1</size></heightmap></geometry></collision></link>
    </model></world></sdf>)");
  EXPECT_THAT(error_of(heightmap, house_options()), AllOf(HasSubstr("terrain::l::c"), HasSubstr("heightmap"), HasSubstr("skip_models")));
  const auto bad = write(tmp / "bad.sdf", "<sdf version=\"1.7\"><world name=\"w\"><model name=\"m\"></world></sdf>");
  EXPECT_THAT(error_of(bad, house_options()), HasSubstr("bad.sdf"));
}

TEST(SdfWorld, NonStaticModelsRelativeMeshesAndModelFiles) {
  omnidwa::test::ScopedTempDir tmp;
  // A relative mesh URI is relative to the SDF file; a non-static model is known by default.
  TriangleMesh box = make_box(Vec3::Zero(), Vec3(1, 1, 1));
  {
    std::ofstream out(tmp / "box.obj");
    for (const auto& v : box.vertices_W) out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
    for (const auto& t : box.triangles) out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  }
  const auto world = write(tmp / "w.sdf", R"(<sdf version="1.7"><world name="w">
    <model name="cart"><pose>1 2 3 0 0 0</pose><link name="l"><collision name="c">
      <geometry><mesh><uri>box.obj</uri><scale>2 1 1</scale></mesh></geometry></collision></link></model>
    <model name="ball"><static>true</static><link name="l"><collision name="c"><pose>0 0 5 0 0 0</pose>
      <geometry><sphere><radius>0.5</radius></sphere></geometry></collision></link></model>
    </world></sdf>)");
  io::SdfWorldOptions o;
  o.use_environment = false;
  const io::SdfWorld w = io::load_sdf_world(world, o);
  ASSERT_EQ(w.known.size(), 2u);
  EXPECT_EQ(w.known[0].file, (tmp / "box.obj").lexically_normal());
  const auto b = bounds_of(w.known[0]);
  expect_near(b[0], Vec3(0, 1.5, 2.5));
  expect_near(b[1], Vec3(2, 2.5, 3.5));
  o.non_static = io::SdfWorldOptions::NonStatic::Skip;
  EXPECT_EQ(io::load_sdf_world(world, o).known.size(), 1u);
  o.non_static = io::SdfWorldOptions::NonStatic::Unknown;
  EXPECT_EQ(io::load_sdf_world(world, o).unknown.size(), 1u);
  // A file holding a <model> (a model.sdf) reads as a world of that model.
  const io::SdfWorld shelf = io::load_sdf_world(kDir / "models/omnidwa_shelf/model.sdf", house_options());
  EXPECT_EQ(shelf.known.size(), 6u);
}

TEST(SdfWorld, ShapesContainTheTrueShapeAndFaceOutward) {
  const TriangleMesh c = io::make_cylinder_mesh(0.5, 2.0, 12);
  EXPECT_GT(signed_volume(c), kPi * 0.25 * 2.0);  // contains the cylinder: more volume
  for (const auto& v : c.vertices_W) EXPECT_NEAR(std::hypot(v.x(), v.y()), 0.5 / std::cos(kPi / 12), 1e-12);
  const TriangleMesh s = io::make_sphere_mesh(1.0, 16);
  EXPECT_GT(signed_volume(s), 4.0 / 3.0 * kPi);
  // Every face plane lies at least r from the centre: the polyhedron contains the sphere.
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto t = s.triangle(i);
    const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    EXPECT_GE(n.dot(t[0]), 1.0 - 1e-12) << "face " << i;
  }
  const TriangleMesh p = io::make_plane_mesh(Vec3(0, 0, 2), 4.0, 2.0);
  const auto b = p.bounds();
  expect_near(b[0], Vec3(-2, -1, 0));
  expect_near(b[1], Vec3(2, 1, 0));
  EXPECT_GT(((p.vertices_W[1] - p.vertices_W[0]).cross(p.vertices_W[2] - p.vertices_W[0])).z(), 0.0);  // faces +normal
  EXPECT_THROW(io::make_cylinder_mesh(0.0, 1.0, 12), std::invalid_argument);
}
}  // namespace OMNIDWA_UNITY_ID
