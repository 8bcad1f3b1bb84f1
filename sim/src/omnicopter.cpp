#include "omnidwa/sim/omnicopter.hpp"

#include <cmath>

namespace omnidwa::sim::omnicopter {

double rotor_azimuth_rad(int k) { return (kRotorAzimuth0_deg + kRotorAzimuthStep_deg * k) * kPi / 180.0; }

double rotor_z_m(int k) { return k % 2 == 0 ? kRotorHeight_m : -kRotorHeight_m; }

double rotor_horizontal_radius_m() {
  return std::sqrt(kRotorDistance_m * kRotorDistance_m - kRotorHeight_m * kRotorHeight_m);
}

Vec3 rotor_position_B(int k) {
  const double r_xy = rotor_horizontal_radius_m();
  const double a = rotor_azimuth_rad(k);
  return Vec3(r_xy * std::cos(a), r_xy * std::sin(a), rotor_z_m(k));
}

Vec3 rotor_thrust_dir_B(int k) {
  const double a = rotor_azimuth_rad(k);
  const Vec3 t(-std::sin(a), std::cos(a), 0.0);
  const auto i = static_cast<std::size_t>(k);
  Vec3 d = (kThrustUpSign[i] * Vec3::UnitZ() + std::sqrt(2.0) * kThrustTangentSign[i] * t) / std::sqrt(3.0);
  d.normalize();
  return d;
}

double rotor_torque_coeff_m(int k) { return k % 2 == 0 ? -kRotorTorqueCoeff_m : kRotorTorqueCoeff_m; }

Vec3 body_box_size_m() { return Vec3(0.47, 0.47, 0.25); }

Vec3 body_rotor_center_B(int k) {
  const double a = rotor_azimuth_rad(k);
  return Vec3(kRotorDistance_m * std::cos(a), kRotorDistance_m * std::sin(a), rotor_z_m(k));
}

std::vector<Sphere> planner_spheres() {
  std::vector<Sphere> s;
  for (int k = 0; k < kRotorCount; ++k) s.push_back({rotor_position_B(k), kRotorSphereRadius_m});
  s.push_back({Vec3(0.0, kBodySphereOffsetY_m, 0.0), kBodySphereRadius_m});
  s.push_back({Vec3(0.0, -kBodySphereOffsetY_m, 0.0), kBodySphereRadius_m});
  return s;
}

CameraMount camera_mount() { return {Pose{Vec3(0.25, 0.0, 0.0), Quat(0.5, -0.5, 0.5, -0.5)}}; }

VehicleModel planner_model() {
  VehicleModel v;
  v.name = "omnicopter";
  v.spheres = planner_spheres();
  v.inflation_m = kInflation_m;
  v.camera = camera_mount();
  return v;
}

}  // namespace omnidwa::sim::omnicopter
