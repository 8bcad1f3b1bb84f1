#pragma once
// The planner's model of the vehicle: the sphere approximation of its collision volume
// (paper section II-B, Fig. 2), the inflation margin, the camera mount and the per-axis
// velocity and acceleration limits that bound the dynamic window (section II-A).
#include <array>
#include <string>
#include <vector>

#include "omnidwa/geometry.hpp"

namespace omnidwa {

//! One sphere of the approximation: centre in the body frame [m], radius [m].
struct Sphere {
  Vec3 center_B = Vec3::Zero();
  double radius_m = 0.0;
};

//! Per-axis limits, axis order vx, vy, vz [m/s, m/s^2], wx, wy, wz [rad/s, rad/s^2].
struct Limits {
  std::array<double, 6> velocity_max{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  std::array<double, 6> acceleration_max{1.0, 1.0, 1.0, 1.5, 1.5, 1.5};
  //! The airframe's largest tilt of body z from world z [rad] (0 = none): a bound on every
  //! rollout pose in both modes, on top of PlannerConfig's per-mode envelope (the tighter wins).
  double tilt_max_rad = 0.0;
  std::vector<std::string> validate() const;
};

//! A pinhole depth camera mounted on the body. T_B_C maps camera-frame points into the
//! body frame; the camera frame is x right, y down, z along the optical axis.
//! Default: at the body origin looking along body +x (camera x = body -y, y = body -z).
struct CameraMount {
  Pose T_B_C{Vec3::Zero(), Quat(0.5, -0.5, 0.5, -0.5)};
  Vec3 optical_axis_B() const { return T_B_C.q_W_B * Vec3::UnitZ(); }
};

struct VehicleModel {
  std::string name = "vehicle";
  std::vector<Sphere> spheres;
  double inflation_m = 0.05;  //!< margin added to every radius: r_inf = radius + inflation
  CameraMount camera;
  Limits limits;

  //! r_inf of sphere i [m].
  double inflated_radius(std::size_t i) const { return spheres[i].radius_m + inflation_m; }

  //! Sphere enclosing every (un-inflated) sphere: centre is the midpoint of the spheres'
  //! bounding box, radius the largest |c_i - c| + r_i. Add inflation_m for the inflated one.
  Sphere bounding_sphere() const;

  //! Every problem, each naming the field and its value; empty when the model is usable.
  std::vector<std::string> validate() const;
};

}  // namespace omnidwa
