#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "omnidwa/sim/depth_camera.hpp"
#include "omnidwa/sim/world.hpp"

using namespace omnidwa;
using namespace omnidwa::sim;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

// Camera looking along world +x (CameraMount's default T_B_C with the body at identity):
// camera x = world -y, camera y = world -z, camera z = world +x.
const Quat kLookAlongX(0.5, -0.5, 0.5, -0.5);

// A wall whose front face is the plane x = x_face, spanning y in [-hy, hy], z in [-hz, hz]
// about (y0, z0), 0.1 m thick.
void add_wall(World& w, double x_face, double hy, double hz, double y0 = 0.0, double z0 = 0.0) {
  w.add_box(Vec3(x_face + 0.05, y0, z0), Vec3(0.1, 2 * hy, 2 * hz));
}

// The faces of an axis-aligned box, each split into n x n quads of 2 triangles (12 n^2).
TriangleMesh tessellated_box(const Vec3& center, double half, int n) {
  TriangleMesh m;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2) {
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      const auto base = static_cast<std::uint32_t>(m.vertices_W.size());
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          Vec3 p = center;
          p[axis] += sign * half;
          p[a1] += -half + 2 * half * i / n;
          p[a2] += -half + 2 * half * j / n;
          m.vertices_W.push_back(p);
        }
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const std::uint32_t v00 = base + i * (n + 1) + j, v10 = v00 + (n + 1), v01 = v00 + 1,
                              v11 = v10 + 1;
          m.triangles.push_back({v00, v10, v11});
          m.triangles.push_back({v00, v11, v01});
        }
    }
  return m;
}

double depth_of(const Pose& T_W_C, const Vec3& p_W) {
  return (T_W_C.q_W_B.conjugate() * (p_W - T_W_C.p_W)).z();
}

}  // namespace

TEST(DepthCamera, ParamsDefaultsAndValidation) {
  DepthCameraParams p;
  EXPECT_TRUE(p.validate().empty());
  EXPECT_EQ(p.width_px, 160);
  EXPECT_EQ(p.height_px, 120);
  // f = 80 / tan(43.5 deg) = 80 / 0.9489646 = 84.30241 px; vfov = 2 atan(60 / f) = 70.88 deg.
  EXPECT_NEAR(p.focal_px(), 84.3024, 1e-3);
  EXPECT_NEAR(p.vertical_fov_deg(), 70.88, 0.01);
  DepthCameraParams bad;
  bad.width_px = 0;
  bad.max_range_m = 0.1;  // < min_range_m = 0.2
  bad.noise_stddev_m = -1;
  bad.pixel_stride = 0;
  EXPECT_EQ(bad.validate().size(), 4u);
  World w;
  EXPECT_THROW(DepthCamera(bad, w), std::invalid_argument);
}

TEST(DepthCamera, WallFillingTheViewGivesExactDepth) {
  EXPECT_TRUE((kLookAlongX * Vec3::UnitZ()).isApprox(Vec3::UnitX()));
  EXPECT_TRUE((kLookAlongX * Vec3::UnitX()).isApprox(-Vec3::UnitY()));
  World w;
  add_wall(w, 3.0, 50.0, 50.0);  // the plane x = 3 covers the whole 87 x 71 deg view
  DepthCamera cam({}, w);
  const Pose T_W_C{Vec3(0, 0, 1), kLookAlongX};
  Rng rng(1);
  std::vector<Vec3> pts;
  cam.capture(T_W_C, rng, pts);
  ASSERT_EQ(pts.size(), 160u * 120u);  // every pixel sees the wall
  for (const auto& p : pts) {
    ASSERT_NEAR(p.x(), 3.0, 1e-6);              // on the wall
    ASSERT_NEAR(depth_of(T_W_C, p), 3.0, 1e-6);  // depth along the optical axis, not range
  }
  // Scan order rows then columns: pixel (u 80, v 60) = cx, cy lies on the optical axis.
  const Vec3 centre = pts[60 * 160 + 80];
  EXPECT_NEAR((centre - Vec3(3, 0, 1)).norm(), 0.0, 1e-9);
  // Pixel (0, 0): d_C = (-80 / f, -60 / f, 1) -> d_W = (1, 80 / f, 60 / f): y = 3 * 80 / f.
  const double f = cam.params().focal_px();
  EXPECT_NEAR(pts[0].y(), 3.0 * 80.0 / f, 1e-9);
  EXPECT_NEAR(pts[0].z(), 1.0 + 3.0 * 60.0 / f, 1e-9);
  DepthImage img;
  cam.capture_depth_image(T_W_C, rng, img);
  ASSERT_EQ(img.cols, 160);
  ASSERT_EQ(img.rows, 120);
  EXPECT_NEAR(img.at(80, 60), 3.0, 1e-12);
  EXPECT_NEAR(img.at(159, 119), 3.0, 1e-12);
}

TEST(DepthCamera, TiltedCameraPointsLieOnTheWallAndOnTheirRays) {
  World w;
  add_wall(w, 3.0, 50.0, 50.0);
  DepthCamera cam({}, w);
  // Yawed 20 deg and pitched 10 deg (down) from looking along x, off the origin.
  const Quat q = Quat(Eigen::AngleAxisd(0.349, Vec3::UnitZ()) * Eigen::AngleAxisd(0.1745, Vec3::UnitY())) *
                 kLookAlongX;
  const Pose T_W_C{Vec3(0.3, -0.2, 1.1), q};
  Rng rng(1);
  std::vector<Vec3> pts;
  cam.capture(T_W_C, rng, pts);
  ASSERT_EQ(pts.size(), 160u * 120u);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ASSERT_NEAR(pts[i].x(), 3.0, 1e-9);
    const int u = static_cast<int>(i % 160), v = static_cast<int>(i / 160);
    const Vec3 d_W = q * cam.ray_direction_C(u, v);
    const Vec3 rel = pts[i] - T_W_C.p_W;
    ASSERT_NEAR(rel.cross(d_W).norm() / d_W.norm(), 0.0, 1e-9);  // on pixel (u, v)'s ray
  }
  // Centre pixel: on the optical axis at depth (3 - 0.3) / (R z).x.
  const Vec3 axis = q * Vec3::UnitZ();
  const Vec3 centre = pts[60 * 160 + 80];
  EXPECT_NEAR((centre - (T_W_C.p_W + (2.7 / axis.x()) * axis)).norm(), 0.0, 1e-9);
}

TEST(DepthCamera, FiniteWallIsSeenByTheRightPixels) {
  World w;
  // Face x = 3, y in [-1, 1], z in [-0.5, 0.5]; camera at the origin looking along x.
  // Pixel (u, v) has d_W = (1, -(u - 80) / f, -(v - 60) / f); it sees the wall iff
  // |3 (u - 80) / f| <= 1 and |3 (v - 60) / f| <= 0.5, f = 84.3024:
  // |u - 80| <= 28.10 -> u in [52, 108] (57 columns); |v - 60| <= 14.05 -> v in [46, 74]
  // (29 rows): 57 * 29 = 1653 points.
  add_wall(w, 3.0, 1.0, 0.5);
  DepthCamera cam({}, w);
  const double f = cam.params().focal_px();
  int expected = 0;
  for (int v = 0; v < 120; ++v)
    for (int u = 0; u < 160; ++u) {
      const double y = 3.0 * std::abs(u - 80) / f, z = 3.0 * std::abs(v - 60) / f;
      ASSERT_GT(std::abs(y - 1.0), 1e-3);  // no ray grazes an edge: the count is unambiguous
      ASSERT_GT(std::abs(z - 0.5), 1e-3);
      if (y <= 1.0 && z <= 0.5) ++expected;
    }
  EXPECT_EQ(expected, 1653);
  Rng rng(3);
  std::vector<Vec3> pts;
  cam.capture(Pose{Vec3::Zero(), kLookAlongX}, rng, pts);
  EXPECT_EQ(static_cast<int>(pts.size()), expected);
  for (const auto& p : pts) {
    EXPECT_NEAR(p.x(), 3.0, 1e-9);
    EXPECT_LE(std::abs(p.y()), 1.0 + 1e-9);
    EXPECT_LE(std::abs(p.z()), 0.5 + 1e-9);
  }
}

TEST(DepthCamera, RangeLimits) {
  const Pose T_W_C{Vec3::Zero(), kLookAlongX};
  Rng rng(5);
  std::vector<Vec3> pts;
  {
    World empty;
    DepthCamera cam({}, empty);
    pts.assign(3, Vec3::Zero());  // replaced, not appended to
    cam.capture(T_W_C, rng, pts);
    EXPECT_TRUE(pts.empty());
  }
  {
    World w;
    add_wall(w, 7.0, 50.0, 50.0);  // depth 7 > max_range 6: nothing
    DepthCamera cam({}, w);
    cam.capture(T_W_C, rng, pts);
    EXPECT_TRUE(pts.empty());
  }
  {
    World w;
    add_wall(w, 5.9, 50.0, 50.0);  // depth 5.9 <= 6: every pixel, although the corner rays'
    DepthCamera cam({}, w);        // range is 5.9 * |d| = 5.9 * 1.54 = 9.1 m > 6
    cam.capture(T_W_C, rng, pts);
    EXPECT_EQ(pts.size(), 19200u);
  }
  {
    World w;
    add_wall(w, 3.0, 50.0, 50.0);
    // A small box nearer than min_range (face x = 0.1, |y|, |z| <= 0.02) occludes the wall
    // and gives no points: pixels with |u - 80| <= 0.2 f = 16.86 and |v - 60| <= 16.86, i.e.
    // u in [64, 96], v in [44, 76]: 33 * 33 = 1089 pixels, so 19200 - 1089 = 18111 points.
    w.add_box(Vec3(0.125, 0, 0), Vec3(0.05, 0.04, 0.04));
    DepthCamera cam({}, w);
    cam.capture(T_W_C, rng, pts);
    EXPECT_EQ(pts.size(), 18111u);
    for (const auto& p : pts) {
      EXPECT_GE(depth_of(T_W_C, p), 0.2);
      EXPECT_LE(depth_of(T_W_C, p), 6.0);
    }
  }
}

TEST(DepthCamera, PixelStrideSubsamples) {
  World w;
  add_wall(w, 3.0, 50.0, 50.0);
  DepthCameraParams p;
  p.pixel_stride = 3;  // columns 0, 3, ..., 159 (54), rows 0, 3, ..., 117 (40)
  DepthCamera cam(p, w);
  EXPECT_EQ(cam.rays_per_frame(), 54u * 40u);
  Rng rng(1);
  std::vector<Vec3> pts;
  cam.capture(Pose{Vec3::Zero(), kLookAlongX}, rng, pts);
  EXPECT_EQ(pts.size(), 54u * 40u);
  DepthImage img;
  cam.capture_depth_image(Pose{Vec3::Zero(), kLookAlongX}, rng, img);
  EXPECT_EQ(img.cols, 54);
  EXPECT_EQ(img.rows, 40);
  EXPECT_EQ(img.stride, 3);
  // Element (col 1, row 2) is pixel (3, 6): its point is at y = -3 (3 - 80) / f.
  EXPECT_NEAR(pts[2 * 54 + 1].y(), -3.0 * (3 - 80) / p.focal_px(), 1e-9);
}

TEST(DepthCamera, NoiseHasTheConfiguredStdDev) {
  World w;
  add_wall(w, 3.0, 50.0, 50.0);
  const Pose T_W_C{Vec3::Zero(), kLookAlongX};
  const auto stats = [&](const DepthCameraParams& p, std::uint64_t seed) {
    DepthCamera cam(p, w);
    Rng rng(seed);
    std::vector<Vec3> pts;
    cam.capture(T_W_C, rng, pts);
    EXPECT_EQ(pts.size(), 19200u);
    double sum = 0, sum2 = 0;
    for (const auto& q : pts) {
      const double e = depth_of(T_W_C, q) - 3.0;
      sum += e;
      sum2 += e * e;
    }
    const double n = static_cast<double>(pts.size());
    const double mean = sum / n;
    return std::pair{mean, std::sqrt(sum2 / n - mean * mean)};
  };
  // n = 19200: the mean's std error is sigma / sqrt(n) = sigma / 138.6, the std dev's about
  // sigma / sqrt(2 n) = sigma / 196; both checked to 5 of those.
  {
    DepthCameraParams p;
    p.noise_stddev_m = 0.01;
    const auto [mean, sd] = stats(p, 11);
    EXPECT_NEAR(mean, 0.0, 5 * 0.01 / 138.6);
    EXPECT_NEAR(sd, 0.01, 5 * 0.01 / 196.0);
  }
  {
    DepthCameraParams p;
    p.noise_per_m2 = 0.002;  // sigma(3 m) = 0.002 * 9 = 0.018 m
    const auto [mean, sd] = stats(p, 12);
    EXPECT_NEAR(mean, 0.0, 5 * 0.018 / 138.6);
    EXPECT_NEAR(sd, 0.018, 5 * 0.018 / 196.0);
  }
  // Same seed, same frame, bit for bit; the noisy points stay on their pixel rays.
  DepthCameraParams p;
  p.noise_stddev_m = 0.05;
  DepthCamera cam(p, w);
  std::vector<Vec3> a, b;
  Rng r1(99), r2(99);
  cam.capture(T_W_C, r1, a);
  cam.capture(T_W_C, r2, b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]);
  const Vec3 d = kLookAlongX * cam.ray_direction_C(80, 60);
  EXPECT_NEAR(a[60 * 160 + 80].cross(d).norm(), 0.0, 1e-9);
  // Zero noise draws nothing from the generator.
  DepthCamera clean({}, w);
  Rng r3(7), r4(7);
  clean.capture(T_W_C, r3, a);
  EXPECT_EQ(r3(), r4());
}

TEST(DepthCamera, MovingSphereAppearsAtItsNewPosition) {
  World w;
  add_wall(w, 5.0, 50.0, 50.0);
  // Sphere r = 0.5 starting at (3, -4, 0), moving +y at 1 m/s from t = 1 s: at t = 5 s its
  // centre is on the optical axis, (3, 0, 0), so the centre pixel sees its front at x = 2.5.
  const int sid = w.add_moving_sphere(Vec3(3, -4, 0), Vec3(0, 1, 0), 0.5, 1.0);
  // A box 0.4 m cube moving -z at 1 m/s from (2, 0, 3) from t = 0: at t = 3 s its centre is
  // (2, 0, 0) and its front face x = 1.8 is in front of the sphere.
  w.add_moving_box(Vec3(2, 0, 3), Vec3(0, 0, -1), Vec3(0.4, 0.4, 0.4));
  (void)sid;
  DepthCamera cam({}, w);
  const Pose T_W_C{Vec3::Zero(), kLookAlongX};
  Rng rng(1);
  DepthImage img;
  cam.capture_depth_image(T_W_C, rng, img);
  EXPECT_NEAR(img.at(80, 60), 5.0, 1e-9);  // t = 0: only the wall on the axis
  w.advance_to(5.0);                        // box now at z = -2, out of the way
  cam.capture_depth_image(T_W_C, rng, img);
  EXPECT_NEAR(img.at(80, 60), 2.5, 1e-9);
  // Pixel (80, 60 - 10): d_W = (1, 0, 10 / f); the sphere surface along it:
  // |t d - c|^2 = 0.25 with c = (3, 0, 0) -> (1 + b^2) t^2 - 6 t + 8.75 = 0, b = 10 / f.
  const double b = 10.0 / cam.params().focal_px();
  const double t = (6.0 - std::sqrt(36.0 - 4.0 * (1 + b * b) * 8.75)) / (2.0 * (1 + b * b));
  EXPECT_NEAR(img.at(80, 50), t, 1e-9);
  w.advance_to(3.0);  // sphere at (3, -2, 0) (off axis), box centre at (2, 0, 0)
  cam.capture_depth_image(T_W_C, rng, img);
  EXPECT_NEAR(img.at(80, 60), 1.8, 1e-9);
  w.advance_to(0.5);  // back before the sphere starts: wall again (box at z = 2.5)
  cam.capture_depth_image(T_W_C, rng, img);
  EXPECT_NEAR(img.at(80, 60), 5.0, 1e-9);
  // Objects added after construction are picked up (full rebuild).
  w.add_moving_sphere(Vec3(1, 0, 0), Vec3::Zero(), 0.25);
  cam.capture_depth_image(T_W_C, rng, img);
  EXPECT_NEAR(img.at(80, 60), 0.75, 1e-9);
}

TEST(DepthCamera, FrameTimeIn100kTriangleWorld) {
  World w;
  // A room of 12 * 92^2 = 101568 triangles, half-size 4 m, around the camera.
  w.add_static_mesh(tessellated_box(Vec3(0, 0, 1), 4.0, 92));
  ASSERT_EQ(w.static_meshes()[0].mesh_W.size(), 101568u);
  DepthCamera cam({}, w);
  Rng rng(1);
  std::vector<Vec3> pts;
  pts.reserve(cam.rays_per_frame());
  const Pose T_W_C{Vec3(0.5, -0.3, 1.2), Quat(Eigen::AngleAxisd(0.4, Vec3::UnitZ())) * kLookAlongX};
  cam.capture(T_W_C, rng, pts);  // warm-up
  ASSERT_EQ(pts.size(), 19200u);  // the room encloses the camera, every depth < 6 m
  for (const auto& p : pts) ASSERT_NEAR(std::max({std::abs(p.x()), std::abs(p.y()), std::abs(p.z() - 1)}), 4.0, 1e-9);
  constexpr int kFrames = 50;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kFrames; ++i) cam.capture(T_W_C, rng, pts);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / kFrames;
  RecordProperty("frame_ms_160x120_101568_triangles", std::to_string(ms));
  std::printf("[ timing ] depth frame 160x120, 101568 triangles: %.3f ms\n", ms);
}
}  // namespace OMNIDWA_UNITY_ID
