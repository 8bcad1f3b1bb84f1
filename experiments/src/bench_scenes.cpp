#include "omnidwa/experiments/bench_scenes.hpp"

#include <cmath>
#include <random>

#include "omnidwa/path_generation.hpp"
#include "omnidwa/sim/depth_camera.hpp"
#include "omnidwa/sim/omnicopter.hpp"
#include "omnidwa/sim/world.hpp"
#include "omnidwa/unknown_obstacles.hpp"

namespace omnidwa::experiments {

const char* to_string(SceneKind k) { return k == SceneKind::Room ? "room" : "clutter"; }

namespace {

// A point uniformly on the surface of an axis-aligned box.
Vec3 on_box_surface(const Vec3& lo, const Vec3& hi, std::mt19937_64& g) {
  std::uniform_real_distribution<double> u(0, 1);
  const Vec3 s = hi - lo;
  const double a[3] = {s.y() * s.z(), s.x() * s.z(), s.x() * s.y()};
  const double total = a[0] + a[1] + a[2];
  double pick = u(g) * total;
  int axis = pick < a[0] ? 0 : (pick < a[0] + a[1] ? 1 : 2);
  Vec3 p(lo.x() + u(g) * s.x(), lo.y() + u(g) * s.y(), lo.z() + u(g) * s.z());
  p[axis] = u(g) < 0.5 ? lo[axis] : hi[axis];
  return p;
}

}  // namespace

VehicleModel bench_vehicle() {
  VehicleModel v;
  v.name = "omnicopter";
  v.spheres = sim::omnicopter::planner_spheres();
  v.inflation_m = sim::omnicopter::kInflation_m;
  return v;
}

BenchScene make_bench_scene(SceneKind kind, std::size_t n, std::uint64_t seed) {
  BenchScene s;
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const Vec3 vehicle(0, 0, 1.5);
  PathGenerationParams pg;
  pg.step_m = 0.1;
  s.path = make_spline_path({Vec3(-3, -0.5, 1.5), Vec3(0, 0, 1.5), Vec3(2, 0.6, 1.6), Vec3(3.2, 0, 1.5)}, pg);
  s.state.T_W_B = {vehicle, Quat(Eigen::AngleAxisd(0.15, Vec3::UnitZ()))};
  s.state.twist_B = {Vec3(0.5, 0.05, 0.0), Vec3(0.0, 0.0, 0.1)};
  auto keep = [&](const Vec3& p) { return (p - vehicle).norm() >= 0.9; };
  while (s.static_points_W.size() < n) {
    Vec3 p;
    if (kind == SceneKind::Room) {
      p = on_box_surface(Vec3(-3.5, -3.5, 0.0), Vec3(3.5, 3.5, 3.5), g);
    } else {
      // Clutter: boxes of 0.2-0.5 m at random spots within 3.5 m of the vehicle.
      const Vec3 c = vehicle + Vec3(u(g) * 7 - 3.5, u(g) * 7 - 3.5, u(g) * 3.0 - 1.5);
      const Vec3 h = Vec3::Constant(0.1 + 0.15 * u(g));
      p = on_box_surface(c - h, c + h, g);
    }
    if (keep(p) && (p - vehicle).norm() < 3.9) s.static_points_W.push_back(p);
  }
  for (int i = 0; i < 60; ++i) s.unknown_points_W.push_back(vehicle + Vec3(1.6, 0.9, 0.0) + Vec3(u(g), u(g), u(g)) * 0.3);
  return s;
}

VehicleModel bench_camera_vehicle() {
  VehicleModel v = bench_vehicle();
  v.camera = sim::omnicopter::camera_mount();
  return v;
}

CameraBoxScene make_camera_box_scene(std::size_t unknown_points, std::size_t static_points, int width_px, int height_px,
                                     bool render_room) {
  CameraBoxScene out;
  out.scene = make_bench_scene(SceneKind::Room, static_points);
  BenchScene& s = out.scene;
  const Pose& T = s.state.T_W_B;
  // The box straddles the path ahead (body x 1.0-2.0 m, slightly to the left).
  sim::World world;
  world.add_box(T.transform(Vec3(1.5, 0.25, 0.0)), Vec3(1.0, 1.2, 1.4), T.q_W_B, false);
  sim::DepthCameraParams cp;
  cp.width_px = width_px;
  cp.height_px = height_px;
  cp.max_range_m = 6.0;
  sim::DepthCamera camera(cp, world);
  const Pose T_W_C = T.compose(bench_camera_vehicle().camera.T_B_C);
  Rng rng(1);
  sim::DepthImage image;
  camera.capture_depth_image(T_W_C, rng, image);
  sim::to_depth_frame(cp, image, T_W_C, out.frame);
  if (render_room) {
    // make_bench_scene's room: [-3.5, 3.5]^2 x [0, 3.5]; walls 0.1 m thick outside it.
    const double h = 3.5, t = 0.1;
    world.add_box(Vec3(0, 0, -0.5 * t), Vec3(2 * h + 2 * t, 2 * h + 2 * t, t), Quat::Identity(), true);
    world.add_box(Vec3(0, 0, h + 0.5 * t), Vec3(2 * h + 2 * t, 2 * h + 2 * t, t), Quat::Identity(), true);
    for (int sx : {-1, 1}) {
      world.add_box(Vec3(sx * (h + 0.5 * t), 0, 0.5 * h), Vec3(t, 2 * h, h), Quat::Identity(), true);
      world.add_box(Vec3(0, sx * (h + 0.5 * t), 0.5 * h), Vec3(2 * h, t, h), Quat::Identity(), true);
    }
    sim::DepthCamera room_camera(cp, world);
    room_camera.capture_depth_image(T_W_C, rng, image);
    sim::to_depth_frame(cp, image, T_W_C, out.frame_with_room);
  }
  auto voxelise = [&](double voxel_m) {
    UnknownObstacleParams up;
    up.memory = ObstacleMemory::Ttl;
    up.confirm_frames = 1;  // one frame: every voxel of it is O_u (the scene is one frame)
    up.voxel_size_m = voxel_m;
    up.max_voxels = 10000000;
    auto map = std::make_unique<UnknownObstacleMap>(up);
    map->integrate(out.frame, 0.0, nullptr);
    return map;
  };
  // The count falls (not strictly) as the voxel grows: bisect on the voxel edge.
  double lo = 0.01, hi = 0.5;
  for (int it = 0; it < 30; ++it) {
    const double mid = 0.5 * (lo + hi);
    (voxelise(mid)->size() > unknown_points ? lo : hi) = mid;
  }
  const auto a = voxelise(lo), b = voxelise(hi);
  const auto diff = [&](std::size_t n) { return n > unknown_points ? n - unknown_points : unknown_points - n; };
  const bool take_lo = diff(a->size()) < diff(b->size());
  out.voxel_size_m = take_lo ? lo : hi;
  s.unknown_points_W = (take_lo ? a : b)->points();
  return out;
}

}  // namespace omnidwa::experiments
