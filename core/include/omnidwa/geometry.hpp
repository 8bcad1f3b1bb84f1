#pragma once
// Poses, twists and the exact constant-twist motion used by every rollout.
//
// Frame convention (the one place it is stated): the world frame W is z-up; the body frame B
// is the vehicle's: x forward (the camera side), y left, z up. A commanded twist is a BODY-FRAME twist (v_B, omega_B): v_B is the
// velocity of the body origin expressed in B, omega_B the angular velocity expressed in B.
// Held constant, it moves the vehicle as T_W_B(t) = T_W_B(0) * exp(t * [omega_B, v_B]^),
// i.e. dp_W/dt = R_W_B v_B and dR_W_B/dt = R_W_B [omega_B]x.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <numbers>
#include <string>

namespace omnidwa {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
using Mat3 = Eigen::Matrix3d;

//! The one pi of the code base.
inline constexpr double kPi = std::numbers::pi;
//! How far a quaternion's norm may be from 1 where it enters (files, messages, states); it is
//! normalised there. The one such tolerance (PlannerConfig::max_quaternion_norm_error defaults to it).
inline constexpr double kQuatNormTolerance = 1e-3;

//! A rigid transform T_W_B: position p_W of the body origin and orientation q_W_B
//! (Hamilton, unit norm). Maps body-frame points x_B to world-frame points p_W + R x_B.
struct Pose {
  Vec3 p_W = Vec3::Zero();
  Quat q_W_B = Quat::Identity();

  Vec3 transform(const Vec3& x_B) const { return p_W + q_W_B * x_B; }
  Pose compose(const Pose& T_B_C) const { return {transform(T_B_C.p_W), q_W_B * T_B_C.q_W_B}; }
};

//! A body-frame twist: linear velocity v_B [m/s] and angular velocity omega_B [rad/s].
struct Twist {
  Vec3 v_B = Vec3::Zero();
  Vec3 omega_B = Vec3::Zero();

  //! Axis order used everywhere a twist is an array: vx, vy, vz, wx, wy, wz.
  std::array<double, 6> to_array() const {
    return {v_B.x(), v_B.y(), v_B.z(), omega_B.x(), omega_B.y(), omega_B.z()};
  }
  static Twist from_array(const std::array<double, 6>& a) {
    return {Vec3(a[0], a[1], a[2]), Vec3(a[3], a[4], a[5])};
  }
};

//! Exact SO(3) exponential of a rotation vector phi [rad] (Rodrigues), stable near zero.
Quat so3_exp(const Vec3& phi);

//! Exact closed-form SE(3) exponential: the pose reached after holding body twist `xi`
//! for `t` seconds from T_W_B0. Stable for |omega| t -> 0 (series expansion); no allocation.
Pose integrate_twist(const Pose& T_W_B0, const Twist& xi, double t);

//! The body-frame increment exp(t * xi^) alone (the pose of B(t) in B(0)).
Pose twist_increment(const Twist& xi, double t);

//! Rotation angle between two unit quaternions in [0, pi] (double cover handled).
double rotation_angle(const Quat& a, const Quat& b);

//! True if every component is finite.
bool all_finite(const Vec3& v);
bool all_finite(const Quat& q);
bool all_finite(const Pose& T);
bool all_finite(const Twist& xi);

}  // namespace omnidwa
