// DepthCamera -> core DepthFrame (to_depth_frame), and the Raycast obstacle memory fed by the
// real ray-cast camera.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "omnidwa/sim/depth_camera.hpp"
#include "omnidwa/sim/world.hpp"
#include "omnidwa/unknown_obstacles.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;
using namespace omnidwa::sim;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

// Camera looking along world +x (camera x = world -y, camera y = world -z).
const Quat kLookAlongX(0.5, -0.5, 0.5, -0.5);
const Pose kCam{Vec3(0, 0, 1), kLookAlongX};

Pose yawed(double yaw_rad) {
  return Pose{kCam.p_W, Quat(Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ())) * kLookAlongX};
}

DepthFrame frame_of(DepthCamera& cam, const Pose& T_W_C, std::uint64_t seed = 1) {
  Rng rng(seed);
  DepthImage img;
  cam.capture_depth_image(T_W_C, rng, img);
  DepthFrame f;
  to_depth_frame(cam.params(), img, T_W_C, f);
  return f;
}

std::size_t count_near(const UnknownObstacleMap& m, const Vec3& c, double r) {
  return static_cast<std::size_t>(
      std::count_if(m.points().begin(), m.points().end(), [&](const Vec3& p) { return (p - c).norm() < r; }));
}

UnknownObstacleParams raycast() {
  UnknownObstacleParams p;
  p.memory = ObstacleMemory::Raycast;
  p.confirm_frames = 1;  // one frame puts a voxel in O_u (confirmation: test_unknown_obstacles_confirm.cpp)
  return p;
}

}  // namespace

TEST(DepthFrameBridge, CameraModelPointsAndNoReturnPixels) {
  for (int stride : {1, 3}) {
    SCOPED_TRACE(stride);
    World w;
    w.add_box(Vec3(3.0, 0.0, 1.0), Vec3(0.6, 0.6, 0.6));          // in the middle of the view
    w.add_box(Vec3(0.12, -0.05, 1.0), Vec3(0.02, 0.02, 0.02));    // nearer than min range (0.2 m)
    DepthCameraParams p;
    p.pixel_stride = stride;
    DepthCamera cam(p, w);
    Rng rng_a(5), rng_b(5);
    std::vector<Vec3> pts;
    cam.capture(kCam, rng_a, pts);
    DepthImage img;
    cam.capture_depth_image(kCam, rng_b, img);
    ASSERT_EQ(img.no_hit.size(), img.depth_m.size());
    DepthFrame f;
    to_depth_frame(p, img, kCam, f);
    EXPECT_TRUE(f.valid());
    EXPECT_EQ(f.camera.width_px, p.sampled_cols());
    EXPECT_EQ(f.camera.height_px, p.sampled_rows());
    EXPECT_EQ(f.camera.fx_px, p.focal_px() / stride);
    EXPECT_EQ(f.camera.min_range_m, p.min_range_m);
    EXPECT_EQ(f.camera.max_range_m, p.max_range_m);
    // The same points as capture(), bit for bit, in the same order.
    ASSERT_EQ(f.points_W.size(), pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i)
      for (int a = 0; a < 3; ++a) ASSERT_TRUE(test::same_bits(f.points_W[i][a], pts[i][a]));
    // Each pixel's ray is that of its full-image pixel: a return projects back into its pixel.
    const Mat3 R_C_W = kCam.q_W_B.toRotationMatrix().transpose();
    std::size_t returns = 0, no_return = 0, no_info = 0;
    for (int r = 0; r < f.camera.height_px; ++r)
      for (int c = 0; c < f.camera.width_px; ++c) {
        const double d = f.at(c, r);
        if (d == DepthFrame::kNoReturn) {
          ++no_return;
        } else if (d == DepthFrame::kNoInfo) {
          ++no_info;
        } else {
          const Vec3 p_W = kCam.p_W + d * (kCam.q_W_B * cam.ray_direction_C(c * stride, r * stride));
          const Vec3 p_C = R_C_W * (p_W - kCam.p_W);
          ASSERT_NEAR(f.camera.u_of(p_C), c, 1e-9);
          ASSERT_NEAR(f.camera.v_of(p_C), r, 1e-9);
          ++returns;
        }
      }
    EXPECT_EQ(returns, pts.size());
    EXPECT_GT(no_return, returns) << "open space around the box: nothing within max range";
    EXPECT_GT(no_info, 0u) << "the tiny box nearer than min range occludes but gives no depth";
    // The on-axis pixel sees the box's face at 2.7 m; pixel (118, 60) the near box (its face
    // at 0.11 m covers u in [110.6, 126], v in [52.3, 67.7]): no information; pixel (0, 0)
    // open space.
    if (stride == 1) {
      EXPECT_NEAR(f.at(80, 60), 2.7, 1e-9);
      EXPECT_EQ(f.at(118, 60), DepthFrame::kNoInfo);
      EXPECT_EQ(f.at(0, 0), DepthFrame::kNoReturn);
    }
    // A stale image without no_hit: every 0 is no information.
    DepthImage old = img;
    old.no_hit.clear();
    DepthFrame g;
    to_depth_frame(p, old, kCam, g);
    EXPECT_EQ(std::count(g.depth_m.begin(), g.depth_m.end(), DepthFrame::kNoReturn), 0);
    // A mismatched image is an error.
    DepthCameraParams other = p;
    other.width_px = 100;
    EXPECT_THROW(to_depth_frame(other, img, kCam, g), std::invalid_argument);
  }
}

TEST(DepthFrameBridge, NoisyDepthOutOfRangeIsNoInformationNotNoReturn) {
  World w;
  w.add_box(Vec3(5.99, 0.0, 1.0), Vec3(0.02, 20, 20));  // front face at 5.98 m, max range 6 m
  DepthCameraParams p;
  p.noise_stddev_m = 0.05;
  p.pixel_stride = 4;
  DepthCamera cam(p, w);
  const DepthFrame f = frame_of(cam, kCam);
  const auto inf = std::count(f.depth_m.begin(), f.depth_m.end(), DepthFrame::kNoReturn);
  const auto zero = std::count(f.depth_m.begin(), f.depth_m.end(), DepthFrame::kNoInfo);
  EXPECT_EQ(inf, 0) << "every ray hits the wall within max range";
  EXPECT_GT(zero, 0) << "some noisy depths fall beyond max range: no information";
}

TEST(DepthFrameBridge, RealCameraClearsARemovedBoxKeepsItOutOfView) {
  const Vec3 box_c(2.5, 0.03, 1.02);
  World with_box, without;
  for (World* w : {&with_box, &without}) w->add_box(Vec3(4.55, 0, 1), Vec3(0.1, 30, 30));  // wall at 4.5 m
  with_box.add_box(box_c, Vec3(0.5, 0.5, 0.5));
  DepthCamera cam_box({}, with_box), cam_free({}, without);
  UnknownObstacleMap map(raycast());
  map.integrate(frame_of(cam_box, kCam), 0.0, nullptr);
  const std::size_t box_voxels = count_near(map, box_c, 0.5);
  ASSERT_GT(box_voxels, 20u);
  const std::size_t total = map.size();
  // The camera turned away (and to the side): kept.
  for (double yaw : {kPi, kPi / 2, -0.9}) {
    EXPECT_EQ(map.integrate(frame_of(cam_free, yawed(yaw)), 1.0, nullptr).cleared, 0u);
    EXPECT_EQ(count_near(map, box_c, 0.5), box_voxels);
  }
  EXPECT_GE(map.size(), total);
  // Looking again with the box removed: every box voxel is seen through.
  const auto& s = map.integrate(frame_of(cam_free, kCam), 2.0, nullptr);
  EXPECT_EQ(s.cleared, box_voxels);
  EXPECT_EQ(count_near(map, box_c, 0.5), 0u);
}

TEST(DepthFrameBridge, RealCameraMovingSphereLeavesNoWallBehind) {
  // A threat crossing the view at 3 m in front of a wall, seen at A (t = 0) and B (t = 1).
  World w;
  w.add_box(Vec3(4.55, 0, 1), Vec3(0.1, 30, 30));
  const Vec3 A(3.0, 1.0, 1.0), v(0, -2.0, 0);
  w.add_moving_sphere(A, v, 0.3);
  DepthCamera cam({}, w);
  UnknownObstacleMap map(raycast());
  w.advance_to(0.0);
  map.integrate(frame_of(cam, kCam), 0.0, nullptr);
  const std::size_t at_a = count_near(map, A, 0.45);
  ASSERT_GT(at_a, 10u);
  w.advance_to(1.0);
  const Vec3 B = A + v;
  const auto& s = map.integrate(frame_of(cam, kCam), 1.0, nullptr);
  EXPECT_GE(s.cleared, at_a);
  EXPECT_EQ(count_near(map, A, 0.45), 0u) << "the vacated voxels are seen through";
  EXPECT_GT(count_near(map, B, 0.45), 10u);
}
}  // namespace OMNIDWA_UNITY_ID
