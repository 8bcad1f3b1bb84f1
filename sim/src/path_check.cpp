#include "omnidwa/sim/path_check.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "omnidwa/io/json.hpp"
#include "omnidwa/io/map_cache.hpp"
#include "omnidwa/validation.hpp"

namespace omnidwa::sim {

PathCheckResult check_path(const GlobalPath& path, const VehicleModel& vehicle, const DistanceQuery& map, double step_m) {
  if (!(std::isfinite(step_m) && step_m > 0.0))
    throw std::invalid_argument("check_path: step_m = " + format_number(step_m) + " must be finite and > 0");
  if (path.empty()) throw std::invalid_argument("check_path: the path has no waypoints");
  throw_if_invalid(vehicle.validate(), "check_path: vehicle");
  PathCheckResult r;
  r.step_m = step_m;
  r.path_length_m = path.length();
  r.map_points = map.size();
  const double L = path.length();
  std::vector<double> at;
  for (std::size_t k = 0; static_cast<double>(k) * step_m < L; ++k) at.push_back(static_cast<double>(k) * step_m);
  at.push_back(L);  // the end (the only pose of a one-waypoint path)
  for (const double s : at) {
    const Waypoint w = path.at_arc_length(s);
    PathPoseClearance p;
    p.arc_length_m = s;
    p.T_W_B = {w.p_W, w.q_W_B};
    p.clearance_m = std::numeric_limits<double>::infinity();
    bool hit = false;
    for (std::size_t i = 0; i < vehicle.spheres.size(); ++i) {
      const Vec3 c = p.T_W_B.transform(vehicle.spheres[i].center_B);
      std::size_t idx = 0;
      const double d2 = map.nearest_squared(c, &idx);
      if (!std::isfinite(d2)) continue;  // empty map
      const double r_inf = vehicle.inflated_radius(i);
      hit = hit || d2 < r_inf * r_inf;  // eq. 1, the planner's predicate
      const double clearance = std::sqrt(d2) - r_inf;
      if (clearance < p.clearance_m) {
        p.clearance_m = clearance;
        p.sphere = i;
        p.obstacle_W = map.points()[idx];
      }
    }
    ++r.poses;
    if (!std::isfinite(p.clearance_m)) continue;
    if (hit) {
      ++r.poses_in_collision;
      if (!r.first_collision) r.first_collision = p;
    }
    if (!r.narrowest || p.clearance_m < r.narrowest->clearance_m) r.narrowest = p;
  }
  return r;
}

PathCheckResult check_scenario_path(const ScenarioSpec& spec, const std::filesystem::path& cache_dir, double step_m) {
  std::vector<Vec3> points;
  if (!spec.world.known_meshes.empty())
    points = io::build_static_map_entries(spec.world.known_meshes, spec.map, {cache_dir, !cache_dir.empty() && spec.map_cache});
  const KdTreeMap map(std::move(points));
  return check_path(spec.path, spec.vehicle, map, step_m);
}

namespace {
io::Json pose_json(const PathPoseClearance& p) {
  io::Json j;
  const Quat& q = p.T_W_B.q_W_B;
  j.set("arc_length_m", p.arc_length_m);
  j.set("position", std::vector<double>{p.T_W_B.p_W.x(), p.T_W_B.p_W.y(), p.T_W_B.p_W.z()});
  j.set("orientation", std::vector<double>{q.w(), q.x(), q.y(), q.z()});
  j.set("clearance_m", p.clearance_m);
  j.set("sphere", p.sphere);
  j.set("obstacle", std::vector<double>{p.obstacle_W.x(), p.obstacle_W.y(), p.obstacle_W.z()});
  return j;
}
}  // namespace

io::Json path_check_json(const PathCheckResult& r) {
  io::Json j;
  j.set("collision_free", r.collision_free());
  j.set("poses", r.poses);
  j.set("poses_in_collision", r.poses_in_collision);
  j.set("step_m", r.step_m);
  j.set("path_length_m", r.path_length_m);
  j.set("map_points", r.map_points);
  j.set("first_collision", r.first_collision ? pose_json(*r.first_collision) : io::Json::parse("null", "null"));
  j.set("narrowest", r.narrowest ? pose_json(*r.narrowest) : io::Json::parse("null", "null"));
  return j;
}

std::string describe(const PathPoseClearance& p) {
  const auto v = [](const Vec3& x) {
    char b[96];
    std::snprintf(b, sizeof b, "(%.3f, %.3f, %.3f)", x.x(), x.y(), x.z());
    return std::string(b);
  };
  char s[96];
  std::snprintf(s, sizeof s, "s = %.2f m, position ", p.arc_length_m);
  char c[64];
  std::snprintf(c, sizeof c, ": clearance %.3f m (sphere %zu, obstacle point ", p.clearance_m, p.sphere);
  return s + v(p.T_W_B.p_W) + c + v(p.obstacle_W) + ")";
}

}  // namespace omnidwa::sim
