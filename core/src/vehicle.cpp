#include "omnidwa/vehicle.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace omnidwa {
namespace {
const char* const kAxis[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};

// Shortest text that reads back as the same double.
std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
}  // namespace

std::vector<std::string> Limits::validate() const {
  std::vector<std::string> p;
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(velocity_max[i]) || velocity_max[i] <= 0.0)
      p.push_back("limits.velocity_max." + std::string(kAxis[i]) + " must be finite and > 0, got " +
                  num(velocity_max[i]));
    if (!std::isfinite(acceleration_max[i]) || acceleration_max[i] <= 0.0)
      p.push_back("limits.acceleration_max." + std::string(kAxis[i]) +
                  " must be finite and > 0, got " + num(acceleration_max[i]));
  }
  return p;
}

Sphere VehicleModel::bounding_sphere() const {
  Sphere b;
  if (spheres.empty()) return b;
  Vec3 lo = spheres[0].center_B, hi = lo;
  for (const auto& s : spheres) {
    lo = lo.cwiseMin(s.center_B - Vec3::Constant(s.radius_m));
    hi = hi.cwiseMax(s.center_B + Vec3::Constant(s.radius_m));
  }
  b.center_B = 0.5 * (lo + hi);
  for (const auto& s : spheres)
    b.radius_m = std::max(b.radius_m, (s.center_B - b.center_B).norm() + s.radius_m);
  return b;
}

std::vector<std::string> VehicleModel::validate() const {
  std::vector<std::string> p;
  if (spheres.empty()) p.push_back("spheres: at least one sphere is required, got none");
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const auto& s = spheres[i];
    const std::string f = "spheres[" + std::to_string(i) + "]";
    if (!all_finite(s.center_B))
      p.push_back(f + ".center must be finite, got (" + num(s.center_B.x()) + ", " +
                  num(s.center_B.y()) + ", " + num(s.center_B.z()) + ")");
    if (!std::isfinite(s.radius_m) || s.radius_m <= 0.0)
      p.push_back(f + ".radius_m must be finite and > 0, got " + num(s.radius_m));
  }
  if (!std::isfinite(inflation_m) || inflation_m < 0.0)
    p.push_back("inflation_m must be finite and >= 0, got " + num(inflation_m));
  if (!all_finite(camera.T_B_C.p_W) || !all_finite(camera.T_B_C.q_W_B))
    p.push_back("camera.pose must be finite");
  else if (std::abs(camera.T_B_C.q_W_B.norm() - 1.0) > 1e-6)
    p.push_back("camera.pose quaternion must have unit norm, got norm " +
                num(camera.T_B_C.q_W_B.norm()));
  for (auto& e : limits.validate()) p.push_back(std::move(e));
  return p;
}

std::string format_number(double v) { return num(v); }

std::string format_vec(const Vec3& v) {
  std::string s(1, '(');
  s += num(v.x());
  s += ", ";
  s += num(v.y());
  s += ", ";
  s += num(v.z());
  s += ')';
  return s;
}

void throw_if_invalid(const std::vector<std::string>& problems, const std::string& what) {
  if (problems.empty()) return;
  std::string msg = what + ": " + std::to_string(problems.size()) + " problem(s):";
  for (const auto& p : problems) msg += "\n  - " + p;
  throw std::invalid_argument(msg);
}

}  // namespace omnidwa
