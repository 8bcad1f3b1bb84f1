#include "omnidwa/vehicle.hpp"
#include "omnidwa/validation.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace omnidwa {
namespace {
const char* const kAxis[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};

}  // namespace

std::vector<std::string> Limits::validate() const {
  std::vector<std::string> p;
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(velocity_max[i]) || velocity_max[i] <= 0.0)
      p.push_back("limits.velocity_max." + std::string(kAxis[i]) + " must be finite and > 0, got " +
                  format_number(velocity_max[i]));
    if (!std::isfinite(acceleration_max[i]) || acceleration_max[i] <= 0.0)
      p.push_back("limits.acceleration_max." + std::string(kAxis[i]) +
                  " must be finite and > 0, got " + format_number(acceleration_max[i]));
  }
  if (!std::isfinite(tilt_max_rad) || tilt_max_rad < 0.0 || tilt_max_rad > kPi)
    p.push_back("limits.tilt_max_deg must be in [0, 180] (0 = none), got " + format_number(tilt_max_rad * 180.0 / kPi));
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
      p.push_back(f + ".center must be finite, got (" + format_number(s.center_B.x()) + ", " +
                  format_number(s.center_B.y()) + ", " + format_number(s.center_B.z()) + ")");
    if (!std::isfinite(s.radius_m) || s.radius_m <= 0.0)
      p.push_back(f + ".radius_m must be finite and > 0, got " + format_number(s.radius_m));
  }
  if (!std::isfinite(inflation_m) || inflation_m < 0.0)
    p.push_back("inflation_m must be finite and >= 0, got " + format_number(inflation_m));
  if (!all_finite(camera.T_B_C.p_W) || !all_finite(camera.T_B_C.q_W_B))
    p.push_back("camera.pose must be finite");
  else if (std::abs(camera.T_B_C.q_W_B.norm() - 1.0) > kQuatNormTolerance)
    p.push_back("camera.pose quaternion must have unit norm, got norm " +
                format_number(camera.T_B_C.q_W_B.norm()));
  for (auto& e : limits.validate()) p.push_back(std::move(e));
  return p;
}

}  // namespace omnidwa
