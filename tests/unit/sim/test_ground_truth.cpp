#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "omnidwa/sim/ground_truth.hpp"
#include "omnidwa/sim/world.hpp"

using namespace omnidwa;
using namespace omnidwa::sim;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

// Farthest +x point of the default body (rotor axes = body z), by hand:
//  - central box: x = 0.47 / 2 = 0.235;
//  - rotor discs k = 0 (22.5 deg, z = +0.1) and k = 7 (337.5 deg, z = -0.1): centre
//    x = 0.45 cos 22.5 deg = 0.45 * 0.9238795325 = 0.4157457896, a horizontal disc of radius
//    0.10 reaches x = 0.5157457896;
//  - arms end at the rotor centres: x <= 0.4157 + 0.015 sqrt 2 = 0.437.
// So x_max = 0.45 cos(pi / 8) + 0.10.
const double kXMax = 0.45 * std::cos(M_PI / 8.0) + 0.10;

// A wall whose face is the plane x = x_face (0.1 m thick, 20 x 20 m).
TriangleMesh wall_mesh(double x_face) { return make_box(Vec3(x_face + 0.05, 0, 0), Vec3(0.1, 20, 20)); }

}  // namespace

TEST(GroundTruth, DefaultBodyLayout) {
  const BodyGeometry g = BodyGeometry::omnicopter_default();
  EXPECT_TRUE(g.validate().empty());
  ASSERT_EQ(g.parts.size(), 17u);  // body, 8 arms, 8 rotors
  EXPECT_EQ(g.parts[0].kind, BodyPrimitive::Box);
  EXPECT_TRUE(g.parts[0].size_m.isApprox(Vec3(0.47, 0.47, 0.25)));
  const auto c = BodyGeometry::omnicopter_rotor_centers_B();
  ASSERT_EQ(c.size(), 8u);
  for (int k = 0; k < 8; ++k) {
    EXPECT_NEAR(c[k].head<2>().norm(), 0.45, 1e-12);
    EXPECT_NEAR(std::atan2(c[k].y(), c[k].x()), std::remainder((22.5 + 45 * k) * M_PI / 180, 2 * M_PI), 1e-12);
    EXPECT_DOUBLE_EQ(c[k].z(), k % 2 == 0 ? 0.1 : -0.1);
    const auto& arm = g.parts[1 + k];
    const auto& rotor = g.parts[9 + k];
    EXPECT_EQ(arm.kind, BodyPrimitive::Box);
    EXPECT_NEAR(arm.size_m.z(), c[k].norm(), 1e-12);  // sqrt(0.45^2 + 0.1^2) = 0.46098
    // The arm's far end (its +z face centre) is the rotor centre.
    EXPECT_NEAR((arm.T_B_P.transform(Vec3(0, 0, 0.5 * arm.size_m.z())) - c[k]).norm(), 0.0, 1e-12);
    EXPECT_EQ(rotor.kind, BodyPrimitive::Cylinder);
    EXPECT_DOUBLE_EQ(rotor.radius_m, 0.10);
    EXPECT_DOUBLE_EQ(rotor.length_m, 0.02);
    EXPECT_NEAR((rotor.T_B_P.p_W - c[k]).norm(), 0.0, 1e-12);
    EXPECT_NEAR((rotor.T_B_P.q_W_B * Vec3::UnitZ() - Vec3::UnitZ()).norm(), 0.0, 1e-12);
  }
  // Bounding radius: the rotor discs, |c| + sqrt(0.1^2 + 0.01^2) = 0.46098 + 0.10050 = 0.56148.
  EXPECT_NEAR(g.bounding_radius_m(), std::hypot(0.45, 0.1) + std::hypot(0.1, 0.01), 1e-12);
}

TEST(GroundTruth, RotorAxesAreTaken) {
  std::vector<Vec3> axes(8);
  for (int k = 0; k < 8; ++k) axes[k] = Vec3(k % 2 ? 1.0 : -1.0, 0.5, 2.0);  // not unit
  const BodyGeometry g = BodyGeometry::omnicopter_default(axes);
  for (int k = 0; k < 8; ++k)
    EXPECT_NEAR((g.parts[9 + k].T_B_P.q_W_B * Vec3::UnitZ() - axes[k].normalized()).norm(), 0.0, 1e-12);
  EXPECT_THROW(BodyGeometry::omnicopter_default(std::vector<Vec3>(7, Vec3::UnitZ())), std::invalid_argument);
  axes[3] = Vec3::Zero();
  EXPECT_THROW(BodyGeometry::omnicopter_default(axes), std::invalid_argument);
  World w;
  EXPECT_THROW(GroundTruthChecker(BodyGeometry{}, w), std::invalid_argument);  // no parts
  EXPECT_THROW(GroundTruthChecker(BodyGeometry::omnicopter_default(), w, 0.0), std::invalid_argument);
}

TEST(GroundTruth, WallDistanceMatchesHandComputation) {
  World w;
  const int wall = w.add_static_mesh(wall_mesh(1.0));
  GroundTruthChecker gt(BodyGeometry::omnicopter_default(), w);
  const GroundTruthResult r = gt.check(Pose{});
  EXPECT_FALSE(r.contact);
  // 1.0 - 0.5157457896 = 0.4842542104 m, from rotor 0 or rotor 7 (parts 9 and 16).
  EXPECT_NEAR(r.min_distance_m, 1.0 - kXMax, 1e-6);
  EXPECT_EQ(r.closest_object_id, wall);
  EXPECT_TRUE(r.closest_part == 9 || r.closest_part == 16) << r.closest_part;

  // Same with a solid box obstacle (FCL box, not a mesh) and the body shifted by (0.2, 0, 0):
  // 1.0 - 0.2 - x_max = 0.2842542104.
  World wb;
  wb.add_box(Vec3(1.05, 0, 0), Vec3(0.1, 20, 20));
  GroundTruthChecker gtb(BodyGeometry::omnicopter_default(), wb);
  EXPECT_NEAR(gtb.check(Pose{Vec3(0.2, 0, 0), Quat::Identity()}).min_distance_m, 0.8 - kXMax, 1e-6);

  // Yawed by -22.5 deg, rotor 0 sits at azimuth 0: its disc reaches x = 0.45 + 0.10 = 0.55.
  const Pose yawed{Vec3::Zero(), Quat(Eigen::AngleAxisd(-M_PI / 8.0, Vec3::UnitZ()))};
  const GroundTruthResult ry = gt.check(yawed);
  EXPECT_NEAR(ry.min_distance_m, 0.45, 1e-6);
  EXPECT_EQ(ry.closest_part, 9);
}

TEST(GroundTruth, ContactWhenOverlapping) {
  for (const double x_face : {0.5, 0.3, 0.0}) {  // through the rotor discs, the arms, the body
    World w;
    const int id = w.add_static_mesh(wall_mesh(x_face));
    GroundTruthChecker gt(BodyGeometry::omnicopter_default(), w);
    const GroundTruthResult r = gt.check(Pose{});
    EXPECT_TRUE(r.contact) << x_face;
    EXPECT_LE(r.min_distance_m, 0.0);
    EXPECT_EQ(r.closest_object_id, id);
  }
  // Just clear: 0.52 - 0.5157457896 = 0.0042542104 m.
  World w;
  w.add_box(Vec3(0.57, 0, 0), Vec3(0.1, 20, 20));
  GroundTruthChecker gt(BodyGeometry::omnicopter_default(), w);
  const GroundTruthResult r = gt.check(Pose{});
  EXPECT_FALSE(r.contact);
  EXPECT_NEAR(r.min_distance_m, 0.52 - kXMax, 1e-6);
  // Body fully inside a solid box: contact (boxes are solids, meshes are surfaces).
  World inside;
  inside.add_box(Vec3::Zero(), Vec3(3, 3, 3));
  GroundTruthChecker gi(BodyGeometry::omnicopter_default(), inside);
  EXPECT_TRUE(gi.check(Pose{}).contact);
}

TEST(GroundTruth, DistanceIsCapped) {
  World w;
  w.add_static_mesh(wall_mesh(5.0));
  w.add_box(Vec3(0, -4, 0), Vec3(1, 1, 1));
  GroundTruthChecker gt(BodyGeometry::omnicopter_default(), w);  // cap 2 m
  GroundTruthResult r = gt.check(Pose{});
  EXPECT_FALSE(r.contact);
  EXPECT_DOUBLE_EQ(r.min_distance_m, 2.0);
  EXPECT_EQ(r.closest_object_id, -1);
  EXPECT_EQ(r.closest_part, -1);
  GroundTruthChecker wide(BodyGeometry::omnicopter_default(), w, 10.0);
  // Box face y = -3.5 vs rotors 5 / 6 (azimuths 247.5 / 292.5 deg): y = -0.45 sin 67.5 deg - 0.1
  // = -0.5157457896, so 3.5 - 0.5157457896 = 2.9842542104; the wall is 4.48 m away.
  r = wide.check(Pose{});
  EXPECT_NEAR(r.min_distance_m, 3.5 - kXMax, 1e-6);
  EXPECT_EQ(r.closest_object_id, 1);
  // An object added after construction is seen (rebuild): box face z = -1.0 below the body,
  // whose lowest point is the body box bottom z = -0.125 (rotor discs reach only -0.11).
  const int late = w.add_box(Vec3(0, 0, -1.5), Vec3(1, 1, 1));
  r = gt.check(Pose{});
  EXPECT_EQ(r.closest_object_id, late);
  EXPECT_NEAR(r.min_distance_m, 0.875, 1e-6);
  World empty;
  GroundTruthChecker ge(BodyGeometry::omnicopter_default(), empty);
  EXPECT_DOUBLE_EQ(ge.check(Pose{}).min_distance_m, 2.0);
}

TEST(GroundTruth, MovingSphereHitsAtTheRightTime) {
  World w;
  // Sphere r = 0.2 falling along the body z axis from (0, 0, 3) at 1 m/s from t = 1 s:
  // centre z(t) = 3 - (t - 1). The first thing below it is the central box top (z = 0.125;
  // the nearest rotor disc point is 0.35 m off axis at z = 0.11), so the distance is
  // z(t) - 0.2 - 0.125 = 3.675 - t and contact starts at t = 3.675 s.
  const int id = w.add_moving_sphere(Vec3(0, 0, 3), Vec3(0, 0, -1), 0.2, 1.0);
  GroundTruthChecker gt(BodyGeometry::omnicopter_default(), w);
  GroundTruthResult r = gt.check(Pose{});
  EXPECT_DOUBLE_EQ(r.min_distance_m, 2.0);  // 2.675 m at t = 0: beyond the cap
  for (const double t : {2.0, 3.0, 3.5, 3.67}) {
    w.advance_to(t);
    r = gt.check(Pose{});
    EXPECT_FALSE(r.contact) << t;
    EXPECT_NEAR(r.min_distance_m, 3.675 - t, 1e-6) << t;
    EXPECT_EQ(r.closest_object_id, id);
    EXPECT_EQ(r.closest_part, 0);
  }
  for (const double t : {3.68, 4.0}) {
    w.advance_to(t);
    r = gt.check(Pose{});
    EXPECT_TRUE(r.contact) << t;
    EXPECT_EQ(r.closest_object_id, id);
  }
  // A slab 4 x 0.2 x 4 m at (0, 3, 0) moving -y at 2 m/s from t = 0: its face is the plane
  // y(t) = 2.9 - 2 t across the whole body. The body's farthest +y point is, by the 8-fold
  // symmetry, on rotors 1 / 2 (67.5 / 112.5 deg): 0.45 sin 67.5 deg + 0.1 = x_max.
  World wb;
  const int bid = wb.add_moving_box(Vec3(0, 3, 0), Vec3(0, -2, 0), Vec3(4, 0.2, 4));
  GroundTruthChecker gb(BodyGeometry::omnicopter_default(), wb);
  wb.advance_to(0.5);  // face at 1.9: d = 1.9 - 0.5157457896 = 1.3842542104
  r = gb.check(Pose{});
  EXPECT_EQ(r.closest_object_id, bid);
  EXPECT_NEAR(r.min_distance_m, 1.9 - kXMax, 1e-6);
  EXPECT_TRUE(r.closest_part == 10 || r.closest_part == 11) << r.closest_part;
  wb.advance_to(1.19);  // face at 0.52: d = 0.0042542104, clear
  r = gb.check(Pose{});
  EXPECT_FALSE(r.contact);
  EXPECT_NEAR(r.min_distance_m, 0.52 - kXMax, 1e-6);
  wb.advance_to(1.2);  // face at 0.50 < 0.5157: contact
  EXPECT_TRUE(gb.check(Pose{}).contact);
}

TEST(GroundTruth, CheckTimeIn100kTriangleWorld) {
  World w;
  // A room made of 101568 triangles (see test_depth_camera) plus ten boxes and two spheres.
  TriangleMesh room;
  const int n = 92;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2) {
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      const auto base = static_cast<std::uint32_t>(room.vertices_W.size());
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          Vec3 p = Vec3::Zero();
          p[axis] = sign * 4.0;
          p[a1] = -4.0 + 8.0 * i / n;
          p[a2] = -4.0 + 8.0 * j / n;
          room.vertices_W.push_back(p);
        }
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const std::uint32_t v00 = base + i * (n + 1) + j, v10 = v00 + (n + 1);
          room.triangles.push_back({v00, v10, v10 + 1});
          room.triangles.push_back({v00, v10 + 1, v00 + 1});
        }
    }
  w.add_static_mesh(room);
  for (int k = 0; k < 10; ++k) w.add_box(Vec3(-3.0 + 0.6 * k, 2.5, 0), Vec3(0.3, 0.3, 2));
  w.add_moving_sphere(Vec3(2, -2, 0), Vec3(-0.5, 0.5, 0), 0.3);
  w.add_moving_sphere(Vec3(-2, -2, 1), Vec3(0.5, 0.2, 0), 0.3);
  GroundTruthChecker gt(BodyGeometry::omnicopter_default(), w);
  // Body at (0, 1.2, 0): the nearest box face y = 2.35 is 1.15 m from the body centre.
  const Pose T_W_B{Vec3(0, 1.2, 0), Quat(Eigen::AngleAxisd(0.2, Vec3::UnitZ()))};
  const GroundTruthResult r0 = gt.check(T_W_B);
  EXPECT_FALSE(r0.contact);
  EXPECT_GT(r0.min_distance_m, 0.5);
  EXPECT_LT(r0.min_distance_m, 1.15);
  constexpr int kChecks = 1000;
  double sum = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kChecks; ++i) {
    w.advance_to(1e-3 * i);
    sum += gt.check(T_W_B).min_distance_m;
  }
  const double us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / kChecks;
  EXPECT_GT(sum, 0.0);
  RecordProperty("check_us_101568_triangles_12_objects", std::to_string(us));
  std::printf("[ timing ] ground-truth check, 101568-triangle room + 12 objects: %.1f us\n", us);
}
}  // namespace OMNIDWA_UNITY_ID
