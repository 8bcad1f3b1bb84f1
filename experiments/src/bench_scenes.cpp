#include "omnidwa/experiments/bench_scenes.hpp"

#include <cmath>
#include <random>

#include "omnidwa/path_generation.hpp"
#include "omnidwa/sim/omnicopter.hpp"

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

}  // namespace omnidwa::experiments
