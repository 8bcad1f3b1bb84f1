#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "omnidwa/sim/world.hpp"

using namespace omnidwa;
using namespace omnidwa::sim;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {
void expect_vec_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
  EXPECT_NEAR(a.z(), b.z(), tol);
}
}  // namespace

TEST(World, IdsAreSequentialAcrossKinds) {
  World w;
  EXPECT_EQ(w.add_static_mesh(make_box(Vec3(5, 0, 0), Vec3(1, 1, 1))), 0);
  EXPECT_EQ(w.add_box(Vec3(0, 5, 0), Vec3(1, 2, 3)), 1);
  EXPECT_EQ(w.add_moving_sphere(Vec3(0, 0, 5), Vec3(1, 0, 0), 0.3), 2);
  EXPECT_EQ(w.add_moving_box(Vec3(0, 0, -5), Vec3(0, 1, 0), Vec3(1, 1, 1)), 3);
  EXPECT_EQ(w.add_static_mesh(make_box(Vec3(-5, 0, 0), Vec3(1, 1, 1)), false), 4);
  ASSERT_EQ(w.object_count(), 5u);
  EXPECT_EQ(w.kind(0), ObjectKind::StaticMesh);
  EXPECT_EQ(w.kind(1), ObjectKind::Box);
  EXPECT_EQ(w.kind(2), ObjectKind::MovingSphere);
  EXPECT_EQ(w.kind(3), ObjectKind::MovingBox);
  EXPECT_EQ(w.kind(4), ObjectKind::StaticMesh);
  EXPECT_EQ(w.ref(4).index, 1u);  // second static mesh
  EXPECT_EQ(w.static_meshes()[1].id, 4);
  EXPECT_TRUE(w.is_known(0));
  EXPECT_FALSE(w.is_known(1));  // add_box defaults to unknown
  EXPECT_FALSE(w.is_known(2));  // moving objects are never in the map
  EXPECT_FALSE(w.is_known(4));
  EXPECT_THROW(w.ref(5), std::out_of_range);
  EXPECT_THROW(w.ref(-1), std::out_of_range);
  EXPECT_STREQ(to_string(ObjectKind::MovingSphere), "moving_sphere");
}

TEST(World, MovingSpherePositionsOverTime) {
  World w;
  // p0 = (1, 2, 3), v = (0.5, -1, 0) m/s from t_start = 2 s.
  const int id = w.add_moving_sphere(Vec3(1, 2, 3), Vec3(0.5, -1, 0), 0.25, 2.0);
  const auto& s = w.moving_spheres()[w.ref(id).index];
  expect_vec_near(s.p_W, Vec3(1, 2, 3), 0.0);  // t = 0 < t_start: waits at p0
  w.advance_to(1.999);
  expect_vec_near(s.p_W, Vec3(1, 2, 3), 0.0);
  w.advance_to(2.0);
  expect_vec_near(s.p_W, Vec3(1, 2, 3), 0.0);  // dt = 0
  w.advance_to(3.5);
  expect_vec_near(s.p_W, Vec3(1.75, 0.5, 3), 1e-12);  // dt = 1.5: (1 + 0.75, 2 - 1.5, 3)
  w.advance_to(4.0);
  expect_vec_near(s.p_W, Vec3(2.0, 0.0, 3), 1e-12);  // dt = 2: (1 + 1, 2 - 2, 3)
  EXPECT_DOUBLE_EQ(w.time_s(), 4.0);
  w.advance_to(1.0);  // backwards: a pure function of time
  expect_vec_near(s.p_W, Vec3(1, 2, 3), 0.0);
  expect_vec_near(s.motion.velocity_at(1.0), Vec3::Zero(), 0.0);
  expect_vec_near(s.motion.velocity_at(2.5), Vec3(0.5, -1, 0), 0.0);
  EXPECT_DOUBLE_EQ(s.radius_m, 0.25);
}

TEST(World, MovingBoxPositionsOverTime) {
  World w;
  w.advance_to(10.0);
  // Added at t = 10 with t_start = 0: p(10) = p0 + 10 v = (0, 0, 1) + 10 (0.1, 0.2, -0.1)
  // = (1, 2, 0) immediately.
  const Quat q(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  const int id = w.add_moving_box(Vec3(0, 0, 1), Vec3(0.1, 0.2, -0.1), Vec3(1, 2, 0.5), q);
  const auto& b = w.moving_boxes()[w.ref(id).index];
  expect_vec_near(b.p_W, Vec3(1, 2, 0), 1e-12);
  w.advance_to(12.5);  // (0.1, 0.2, -0.1) * 12.5 + (0, 0, 1) = (1.25, 2.5, -0.25)
  expect_vec_near(b.p_W, Vec3(1.25, 2.5, -0.25), 1e-12);
  EXPECT_NEAR(b.q_W_O.angularDistance(q), 0.0, 1e-12);  // translation only
  EXPECT_TRUE(b.size_m.isApprox(Vec3(1, 2, 0.5)));
}

TEST(World, KnownMapHoldsOnlyKnownStaticObjects) {
  World w;
  w.add_static_mesh(make_box(Vec3(5, 0, 0), Vec3(1, 1, 1)), true);    // 12 triangles, known
  w.add_static_mesh(make_box(Vec3(-5, 0, 0), Vec3(1, 1, 1)), false);  // unknown
  w.add_box(Vec3(0, 5, 0), Vec3(1, 1, 1), Quat::Identity(), true);    // 12 triangles, known
  w.add_box(Vec3(0, -5, 0), Vec3(1, 1, 1));                           // unknown
  w.add_moving_sphere(Vec3(0, 0, 5), Vec3::Zero(), 0.5);              // never in the map
  const TriangleMesh known = w.known_map_mesh_W();
  EXPECT_EQ(known.size(), 24u);
  const auto b = known.bounds();
  // Known: the box around x = 5 ([4.5, 5.5]) and the box around y = 5 ([4.5, 5.5]).
  EXPECT_DOUBLE_EQ(b[0].x(), -0.5);
  EXPECT_DOUBLE_EQ(b[1].x(), 5.5);
  EXPECT_DOUBLE_EQ(b[0].y(), -0.5);
  EXPECT_DOUBLE_EQ(b[1].y(), 5.5);
  EXPECT_EQ(w.static_mesh_W().size(), 48u);  // every static object, known or not
}

TEST(World, StructureRevisionCountsAdds) {
  World w;
  EXPECT_EQ(w.structure_revision(), 0u);
  w.add_box(Vec3::Zero(), Vec3::Ones());
  w.add_moving_sphere(Vec3::Zero(), Vec3::Zero(), 1.0);
  EXPECT_EQ(w.structure_revision(), 2u);
  w.advance_to(3.0);  // time does not change the structure
  EXPECT_EQ(w.structure_revision(), 2u);
}

TEST(World, RejectsBadInput) {
  World w;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(w.add_moving_sphere(Vec3::Zero(), Vec3::Zero(), 0.0), std::invalid_argument);
  EXPECT_THROW(w.add_moving_sphere(Vec3::Zero(), Vec3(nan, 0, 0), 1.0), std::invalid_argument);
  EXPECT_THROW(w.add_box(Vec3::Zero(), Vec3(1, -1, 1)), std::invalid_argument);
  EXPECT_THROW(w.add_box(Vec3::Zero(), Vec3::Ones(), Quat(0, 0, 0, 0)), std::invalid_argument);
  EXPECT_THROW(w.add_moving_box(Vec3::Zero(), Vec3::Zero(), Vec3::Ones(), Quat::Identity(), nan),
               std::invalid_argument);
  TriangleMesh bad = make_box(Vec3::Zero(), Vec3::Ones());
  bad.triangles[3][1] = 8;  // only vertices 0..7
  EXPECT_THROW(w.add_static_mesh(bad), std::invalid_argument);
  EXPECT_THROW(w.advance_to(std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_EQ(w.object_count(), 0u);  // nothing half-added
  try {
    w.add_moving_sphere(Vec3::Zero(), Vec3::Zero(), -2.5);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("radius_m"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-2.5"), std::string::npos) << e.what();
  }
  // A non-unit quaternion is normalised at the input boundary.
  const int id = w.add_box(Vec3::Zero(), Vec3::Ones(), Quat(2, 0, 0, 0));
  EXPECT_NEAR(w.boxes()[w.ref(id).index].q_W_O.norm(), 1.0, 1e-15);
}
}  // namespace OMNIDWA_UNITY_ID
