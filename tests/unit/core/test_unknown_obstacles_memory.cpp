// The obstacle memory of O_u (issue 13): memory Raycast forgets only what a depth frame saw to
// be free, or what left the local box; memory Ttl is the paper's policy, unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "omnidwa/depth_frame.hpp"
#include "omnidwa/unknown_obstacles.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

// Looking along world +x: camera x = world -y, camera y = world -z, camera z = world +x.
const Quat kLookAlongX(0.5, -0.5, 0.5, -0.5);

Quat yawed(double yaw_rad) { return Quat(Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ())) * kLookAlongX; }

PinholeCamera test_camera() {
  PinholeCamera c;
  c.width_px = 64;
  c.height_px = 48;
  c.fx_px = c.fy_px = 40.0;  // 77 x 62 deg
  c.cx_px = 32.0;
  c.cy_px = 24.0;
  c.min_range_m = 0.2;
  c.max_range_m = 6.0;
  return c;
}

struct Aabb {
  Vec3 lo, hi;
};
struct Ball {
  Vec3 c;
  double r;
};
struct Scene {
  std::vector<Aabb> boxes;
  std::vector<Ball> balls;
};

double hit_box(const Vec3& o, const Vec3& d, const Aabb& b) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < b.lo[a] || o[a] > b.hi[a]) return INFINITY;
      continue;
    }
    double ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1 ? t0 : INFINITY;
}

double hit_ball(const Vec3& o, const Vec3& d, const Ball& s) {
  const Vec3 oc = o - s.c;
  const double a = d.squaredNorm(), b = oc.dot(d), c = oc.squaredNorm() - s.r * s.r;
  const double disc = b * b - a * c;
  if (disc < 0.0) return INFINITY;
  const double t = (-b - std::sqrt(disc)) / a;
  return t > 0.0 ? t : INFINITY;
}

// An exact ray caster standing in for a depth camera: depth t along the optical axis (the
// pixel rays have z = 1), kNoReturn beyond max range, kNoInfo nearer than min range.
DepthFrame render(const Scene& scene, const Pose& T_W_C, const PinholeCamera& cam = test_camera()) {
  DepthFrame f;
  f.camera = cam;
  f.T_W_C = T_W_C;
  f.depth_m.resize(cam.pixel_count());
  const Mat3 R = T_W_C.q_W_B.toRotationMatrix();
  for (int v = 0; v < cam.height_px; ++v)
    for (int u = 0; u < cam.width_px; ++u) {
      const Vec3 d = R * cam.ray_direction_C(u, v);
      double t = INFINITY;
      for (const auto& b : scene.boxes) t = std::min(t, hit_box(T_W_C.p_W, d, b));
      for (const auto& s : scene.balls) t = std::min(t, hit_ball(T_W_C.p_W, d, s));
      double& z = f.depth_m[static_cast<std::size_t>(v) * cam.width_px + u];
      if (t > cam.max_range_m) {
        z = DepthFrame::kNoReturn;
      } else if (t < cam.min_range_m) {
        z = DepthFrame::kNoInfo;
      } else {
        z = t;
        f.points_W.push_back(T_W_C.p_W + t * d);
      }
    }
  return f;
}

// Faces off the 0.1 m voxel boundaries.
const Aabb kBox{Vec3(1.85, -0.22, -0.18), Vec3(2.25, 0.18, 0.22)};
const Aabb kWall{Vec3(4.05, -20, -20), Vec3(4.15, 20, 20)};
const Pose kCam{Vec3::Zero(), kLookAlongX};

UnknownObstacleParams raycast() {
  UnknownObstacleParams p;
  p.memory = ObstacleMemory::Raycast;
  p.confirm_frames = 1;  // one frame puts a voxel in O_u (confirmation: test_unknown_obstacles_confirm.cpp)
  return p;
}

bool in_box(const Vec3& p, const Aabb& b, double pad) {
  return (p.array() >= b.lo.array() - pad).all() && (p.array() <= b.hi.array() + pad).all();
}

std::size_t count_in(const UnknownObstacleMap& m, const Aabb& b, double pad = 1e-9) {
  return static_cast<std::size_t>(
      std::count_if(m.points().begin(), m.points().end(), [&](const Vec3& p) { return in_box(p, b, pad); }));
}

std::size_t count_near(const UnknownObstacleMap& m, const Vec3& c, double r) {
  return static_cast<std::size_t>(
      std::count_if(m.points().begin(), m.points().end(), [&](const Vec3& p) { return (p - c).norm() < r; }));
}

}  // namespace

TEST(UnknownObstacleMemory, DefaultIsTheRaycastPolicy) {
  const UnknownObstacleParams p;
  EXPECT_EQ(p.memory, ObstacleMemory::Raycast);
  EXPECT_TRUE(p.validate().empty());
  EXPECT_TRUE(raycast().validate().empty());
}

TEST(UnknownObstacleMemory, BoxSeenThenRemovedAndSeenThroughIsCleared) {
  for (bool wall_behind : {true, false}) {
    SCOPED_TRACE(wall_behind ? "wall behind" : "nothing within max range behind");
    UnknownObstacleMap map(raycast());
    Scene with_box{{kBox}, {}};
    Scene without{{}, {}};
    if (wall_behind) with_box.boxes.push_back(kWall), without.boxes.push_back(kWall);
    const auto& s1 = map.integrate(render(with_box, kCam), 0.0, nullptr);
    EXPECT_EQ(s1.status, IntegrateStatus::Ok);
    EXPECT_EQ(s1.cleared, 0u);
    const std::size_t box_voxels = count_in(map, kBox);
    EXPECT_GE(box_voxels, 16u);  // the 0.4 x 0.4 m front face: 5 x 5 voxels (4-5 per side)
    const std::size_t wall_before = count_in(map, kWall);
    // Still there, and re-observed: nothing is cleared.
    EXPECT_EQ(map.integrate(render(with_box, kCam), 0.5, nullptr).cleared, 0u);
    EXPECT_EQ(count_in(map, kBox), box_voxels);
    // Removed and seen through: every box voxel goes, the wall behind it comes.
    const auto rev = map.revision();
    const auto& s2 = map.integrate(render(without, kCam), 1.0, nullptr);
    EXPECT_EQ(s2.cleared, box_voxels);
    EXPECT_EQ(count_in(map, kBox, 0.1), 0u);
    EXPECT_GT(map.revision(), rev);
    if (wall_behind) EXPECT_GT(count_in(map, kWall), wall_before) << "the wall the box hid";
    else EXPECT_TRUE(map.empty());
    // No TTL in Raycast: the wall stays however long it is not seen.
    EXPECT_EQ(map.expire(100.0), 0u);
  }
}

TEST(UnknownObstacleMemory, OutOfViewIsKept) {
  for (double yaw : {kPi / 2, kPi, -kPi / 2, 0.8}) {  // 0.8 rad: the box just outside the 77 deg view
    SCOPED_TRACE(yaw);
    UnknownObstacleMap map(raycast());
    map.integrate(render({{kBox}, {}}, kCam), 0.0, nullptr);
    const std::size_t n = map.size();
    ASSERT_GT(n, 0u);
    // The camera turned away; the box is gone, but where it was is not in view.
    const auto& s = map.integrate(render({{}, {}}, Pose{Vec3::Zero(), yawed(yaw)}), 1.0, nullptr);
    EXPECT_EQ(s.cleared, 0u);
    EXPECT_EQ(map.size(), n);
  }
  // Partly in view (the box straddles the image edge): kept too, as a whole voxel needs to be seen.
  UnknownObstacleMap map(raycast());
  map.integrate(render({{kBox}, {}}, kCam), 0.0, nullptr);
  const std::size_t n = map.size();
  // Yawed so the box's centre is at the image's right edge.
  const double edge = std::atan2(32.0, 40.0);
  map.integrate(render({{}, {}}, Pose{Vec3::Zero(), yawed(edge)}), 1.0, nullptr);
  EXPECT_LT(map.size(), n) << "the voxels wholly in view are cleared";
  EXPECT_GT(map.size(), 0u) << "those at or beyond the edge are kept";
}

TEST(UnknownObstacleMemory, OccludedBehindAnotherObjectIsKept) {
  UnknownObstacleMap map(raycast());
  map.integrate(render({{kBox, kWall}, {}}, kCam), 0.0, nullptr);
  const std::size_t box_voxels = count_in(map, kBox);
  ASSERT_GT(box_voxels, 0u);
  // The box is removed, but a nearer panel hides where it was.
  const Aabb panel{Vec3(1.03, -0.5, -0.5), Vec3(1.13, 0.5, 0.5)};
  const auto& s = map.integrate(render({{panel, kWall}, {}}, kCam), 1.0, nullptr);
  EXPECT_EQ(count_in(map, kBox), box_voxels);
  EXPECT_GT(count_in(map, panel), 0u);
  EXPECT_EQ(s.cleared, 0u) << "nothing seen through: the panel hides the box and the wall voxels behind it";
}

TEST(UnknownObstacleMemory, NoInformationNeverClears) {
  UnknownObstacleMap map(raycast());
  map.integrate(render({{kBox}, {}}, kCam), 0.0, nullptr);
  const std::size_t n = map.size();
  DepthFrame blind = render({{}, {}}, kCam);
  std::fill(blind.depth_m.begin(), blind.depth_m.end(), DepthFrame::kNoInfo);
  EXPECT_EQ(map.integrate(blind, 1.0, nullptr).cleared, 0u);
  EXPECT_EQ(map.size(), n);
  // NaN and negative depths are no information too.
  std::fill(blind.depth_m.begin(), blind.depth_m.end(), std::nan(""));
  EXPECT_EQ(map.clear_seen_through(blind, 1.0), 0u);
  std::fill(blind.depth_m.begin(), blind.depth_m.end(), -1.0);
  EXPECT_EQ(map.clear_seen_through(blind, 1.0), 0u);
  EXPECT_EQ(map.size(), n);
  // Holes exactly where the box was, nothing within range around it: kept.
  DepthFrame holes = render({{kBox}, {}}, kCam);
  for (double& d : holes.depth_m)
    d = (d == DepthFrame::kNoReturn) ? DepthFrame::kNoReturn : DepthFrame::kNoInfo;
  holes.points_W.clear();
  EXPECT_EQ(map.integrate(holes, 1.0, nullptr).cleared, 0u);
  EXPECT_EQ(map.size(), n);
}

TEST(UnknownObstacleMemory, VoxelsTooNearOrTooFarForTheCameraAreKept) {
  UnknownObstacleMap map(raycast());
  map.integrate(render({{kBox}, {}}, kCam), 0.0, nullptr);
  const std::size_t n = map.size();
  // The camera moved up to 0.1 m in front of the (now removed) box's face: nearer than the
  // camera's min range, so the camera cannot tell.
  EXPECT_EQ(map.integrate(render({{}, {}}, Pose{Vec3(1.75, -0.02, 0.02), kLookAlongX}), 1.0, nullptr).cleared, 0u);
  EXPECT_EQ(map.size(), n);
  // A camera whose max range ends just behind the voxels: "nothing within max range" cannot
  // prove the far part of a voxel free.
  PinholeCamera short_cam = test_camera();
  short_cam.max_range_m = 1.95;
  EXPECT_EQ(map.integrate(render({{}, {}}, kCam, short_cam), 1.0, nullptr).cleared, 0u);
  EXPECT_EQ(map.size(), n);
  // With a longer range it is.
  EXPECT_EQ(map.integrate(render({{}, {}}, kCam), 1.0, nullptr).cleared, n);
}

TEST(UnknownObstacleMemory, AnOlderFrameDoesNotClearANewerObservation) {
  UnknownObstacleMap map(raycast());
  map.integrate(render({{kBox}, {}}, kCam), 2.0, nullptr);
  const std::size_t n = map.size();
  EXPECT_EQ(map.clear_seen_through(render({{}, {}}, kCam), 1.0), 0u);
  EXPECT_EQ(map.size(), n);
  EXPECT_EQ(map.clear_seen_through(render({{}, {}}, kCam), 2.0), n);  // same stamp: clears
}

TEST(UnknownObstacleMemory, MovingSphereLeavesNoWallBehind) {
  // A threat seen at A, then at B with the wall visible through A: A is cleared.
  const Vec3 A(2.03, 0.6, 0.03), B(2.03, -0.6, 0.03);
  for (bool wall : {true, false}) {
    SCOPED_TRACE(wall ? "wall behind" : "open space behind");
    UnknownObstacleMap map(raycast());
    Scene at_a{wall ? std::vector<Aabb>{kWall} : std::vector<Aabb>{}, {{A, 0.25}}};
    Scene at_b{at_a.boxes, {{B, 0.25}}};
    map.integrate(render(at_a, kCam), 0.0, nullptr);
    const std::size_t at_a_voxels = count_near(map, A, 0.4);
    ASSERT_GT(at_a_voxels, 10u);
    const auto& s = map.integrate(render(at_b, kCam), 0.1, nullptr);
    EXPECT_EQ(s.cleared, at_a_voxels);
    EXPECT_EQ(count_near(map, A, 0.4), 0u) << "no wall left behind";
    EXPECT_GT(count_near(map, B, 0.4), 10u);
  }
  // Out of view when it moves: the vacated voxels stay until seen through (or out of the box).
  UnknownObstacleMap map(raycast());
  map.integrate(render({{}, {{A, 0.25}}}, kCam), 0.0, nullptr);
  const std::size_t n = map.size();
  map.integrate(render({{}, {}}, Pose{Vec3::Zero(), yawed(kPi)}), 0.1, nullptr);
  EXPECT_EQ(map.size(), n);
  map.integrate(render({{}, {}}, kCam), 0.2, nullptr);  // looking again
  EXPECT_TRUE(map.empty());
}

TEST(UnknownObstacleMemory, LeavingTheLocalBoxForgets) {
  UnknownObstacleParams p = raycast();
  p.local_box_half_extent_m = 2.0;
  UnknownObstacleMap map(p);
  map.integrate(render({{kBox, kWall}, {}}, kCam), 0.0, nullptr);
  const std::size_t box_voxels = count_in(map, kBox);
  const std::size_t wall_voxels = count_in(map, kWall);
  ASSERT_EQ(box_voxels + wall_voxels, map.size());
  ASSERT_GT(wall_voxels, 0u);
  // Vehicle at the origin: the box (x <= 1.9) is inside +-2 m, the wall (x ~ 4.05) is not.
  const auto rev = map.revision();
  EXPECT_EQ(map.forget_outside(Vec3::Zero()), wall_voxels);
  EXPECT_EQ(map.size(), box_voxels);
  EXPECT_GT(map.revision(), rev);
  EXPECT_EQ(map.forget_outside(Vec3::Zero()), 0u);
  // Every axis counts: 2.5 m to the side.
  EXPECT_EQ(map.forget_outside(Vec3(1.9, 2.5, 0.0)), box_voxels);
  EXPECT_TRUE(map.empty());
  EXPECT_EQ(map.forget_outside(Vec3(NAN, 0, 0)), 0u);
}

TEST(UnknownObstacleMemory, TtlModeIsUnchanged) {
  // Ttl (the paper's policy): the depth-frame overload is exactly the point-cloud one, and the
  // Raycast calls do nothing.
  UnknownObstacleParams ttl;
  ttl.memory = ObstacleMemory::Ttl;
  ttl.confirm_frames = 1;
  UnknownObstacleMap by_frame(ttl), by_cloud(ttl);
  const Scene scenes[] = {{{kBox, kWall}, {}}, {{kWall}, {}}, {{}, {{Vec3(2.03, 0.6, 0.03), 0.25}}}, {{}, {}}};
  double t = 0.0;
  for (int k = 0; k < 12; ++k, t += 0.7) {
    const DepthFrame f = render(scenes[k % 4], Pose{Vec3(0.05 * k, 0, 0), yawed(0.05 * k)});
    const auto sf = by_frame.integrate(f, t, nullptr);
    const auto sc = by_cloud.integrate(f.points_W, f.T_W_C.p_W, t, nullptr);
    EXPECT_EQ(sf.inserted, sc.inserted);
    EXPECT_EQ(sf.refreshed, sc.refreshed);
    EXPECT_EQ(sf.expired, sc.expired);
    EXPECT_EQ(sf.cleared, 0u);
    EXPECT_EQ(by_frame.clear_seen_through(render({{}, {}}, f.T_W_C), t), 0u);
    EXPECT_EQ(by_frame.forget_outside(Vec3(100, 0, 0)), 0u);
    ASSERT_EQ(by_frame.size(), by_cloud.size());
    for (std::size_t i = 0; i < by_frame.size(); ++i) {
      ASSERT_EQ(by_frame.voxels()[i].key, by_cloud.voxels()[i].key);
      for (int a = 0; a < 3; ++a)
        ASSERT_TRUE(test::same_bits(by_frame.voxels()[i].centroid_W[a], by_cloud.voxels()[i].centroid_W[a]));
      ASSERT_EQ(by_frame.voxels()[i].stamp_s, by_cloud.voxels()[i].stamp_s);
    }
    EXPECT_EQ(by_frame.revision(), by_cloud.revision());
  }
  // The TTL still forgets in Ttl mode (a frame 2 s later sees nothing).
  by_frame.integrate(render({{kBox}, {}}, kCam), 20.0, nullptr);
  EXPECT_GT(by_frame.size(), 0u);
  EXPECT_EQ(by_frame.integrate(render({{kBox}, {}}, Pose{Vec3::Zero(), yawed(kPi)}), 22.0, nullptr).expired,
            by_frame.last_stats().expired);
  EXPECT_TRUE(by_frame.empty());
}

TEST(UnknownObstacleMemory, MaxVoxelsStillBoundsTheMemory) {
  UnknownObstacleParams p = raycast();
  p.max_voxels = 40;
  UnknownObstacleMap map(p);
  double t = 0.0;
  std::size_t evicted = 0;
  for (int k = 0; k < 8; ++k, t += 0.1) {
    // The camera turns: new wall voxels every frame, the old ones out of view (kept).
    const auto& s = map.integrate(render({{kWall}, {}}, Pose{Vec3::Zero(), yawed(0.15 * k - 0.5)}), t, nullptr);
    evicted += s.evicted;
    EXPECT_LE(map.size(), 40u);
  }
  EXPECT_EQ(map.size(), 40u);
  EXPECT_GT(evicted, 0u);
  // The newest observations are the ones kept.
  for (const auto& v : map.voxels()) EXPECT_GE(v.stamp_s, 0.5);
}

TEST(UnknownObstacleMemory, CloudOnlyFramesClearOnlyWherePointsAreBehind) {
  UnknownObstacleMap map(raycast());
  map.integrate(render({{kBox}, {}}, kCam), 0.0, nullptr);
  const std::size_t n = map.size();
  // An unorganised cloud of the wall turned into an image: the box is seen through.
  DepthFrame wall = render({{kWall}, {}}, kCam);
  DepthFrame from_cloud;
  from_cloud.camera = wall.camera;
  from_cloud.T_W_C = wall.T_W_C;
  from_cloud.points_W = wall.points_W;
  EXPECT_EQ(depth_image_from_points(from_cloud.points_W, from_cloud), wall.points_W.size());
  // An empty cloud says nothing: kept (a cloud cannot say "nothing within range").
  DepthFrame empty = from_cloud;
  empty.points_W.clear();
  depth_image_from_points(empty.points_W, empty);
  EXPECT_EQ(map.integrate(empty, 1.0, nullptr).cleared, 0u);
  EXPECT_EQ(map.size(), n);
  EXPECT_EQ(map.integrate(from_cloud, 1.0, nullptr).cleared, n);
  EXPECT_EQ(count_in(map, kBox, 0.1), 0u);
}

TEST(UnknownObstacleMemory, InvalidFramesAndParams) {
  UnknownObstacleMap map(raycast());
  map.integrate(render({{kBox}, {}}, kCam), 0.0, nullptr);
  const std::size_t n = map.size();
  DepthFrame bad = render({{}, {}}, kCam);
  bad.depth_m.pop_back();
  EXPECT_EQ(map.integrate(bad, 1.0, nullptr).status, IntegrateStatus::InvalidInput);
  EXPECT_EQ(map.clear_seen_through(bad, 1.0), 0u);
  EXPECT_EQ(map.clear_seen_through(render({{}, {}}, kCam), NAN), 0u);
  EXPECT_EQ(map.size(), n);
  // The point-cloud overload in Raycast inserts only.
  const DepthFrame empty = render({{}, {}}, kCam);
  EXPECT_EQ(map.integrate(empty.points_W, empty.T_W_C.p_W, 1.0, nullptr).cleared, 0u);
  EXPECT_EQ(map.size(), n);

  UnknownObstacleParams p = raycast();
  p.local_box_half_extent_m = 0.0;
  p.clear_margin_m = -0.1;
  p.clear_margin_per_m2 = NAN;
  const auto e = p.validate();
  EXPECT_EQ(e.size(), 3u);
  EXPECT_NE(std::find(e.begin(), e.end(), "unknown_obstacles.local_box_half_extent_m must be in (0, 1000], got 0"),
            e.end());
  EXPECT_NE(std::find(e.begin(), e.end(), "unknown_obstacles.clear_margin_m must be finite and >= 0, got -0.1"),
            e.end());
  UnknownObstacleMap invalid(p);
  EXPECT_EQ(invalid.integrate(render({{kBox}, {}}, kCam), 0.0, nullptr).status, IntegrateStatus::InvalidInput);
  EXPECT_TRUE(invalid.empty());
}
}  // namespace OMNIDWA_UNITY_ID
