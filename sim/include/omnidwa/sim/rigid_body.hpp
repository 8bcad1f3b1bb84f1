#pragma once
// 6-DoF rigid-body dynamics of the simulated vehicle (Newton-Euler in the body frame).
//
// The body origin is the centre of mass and the body axes are the vehicle's B frame
// (geometry.hpp). World frame W is z-up; gravity is g_W = (0, 0, -gravity_mps2).
//   m (dv_B/dt + omega_B x v_B) = F_B + R^T m g_W - c_v (v_B - R^T wind_W) + R^T F_ext_W
//   J domega_B/dt + omega_B x J omega_B = tau_B - c_w omega_B + tau_ext_B
//   dp_W/dt = R v_B,   dq_W_B/dt = 0.5 q_W_B (x) (0, omega_B)
// with R = R_W_B. c_v is a linear drag against the velocity relative to the air (still air
// unless a wind is given), c_w a linear angular drag.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "omnidwa/geometry.hpp"

namespace omnidwa::sim {

using Vec6 = Eigen::Matrix<double, 6, 1>;

//! A body-frame wrench about the body origin: force_B [N], torque_B [N m].
struct Wrench {
  Vec3 force_B = Vec3::Zero();
  Vec3 torque_B = Vec3::Zero();

  //! Stacked (fx, fy, fz, tx, ty, tz).
  Vec6 to_vector() const {
    Vec6 w;
    w << force_B, torque_B;
    return w;
  }
  static Wrench from_vector(const Vec6& w) { return {w.head<3>(), w.tail<3>()}; }
};

//! The simulated truth: pose T_W_B, linear velocity of the body origin v_B [m/s] and
//! angular velocity omega_B [rad/s], both expressed in B.
struct RigidBodyState {
  Pose T_W_B;
  Vec3 v_B = Vec3::Zero();
  Vec3 omega_B = Vec3::Zero();

  Twist twist_B() const { return {v_B, omega_B}; }
};

//! External inputs besides the actuator wrench, held constant over a step.
struct Disturbance {
  Vec3 force_W = Vec3::Zero();   //!< [N], applied at the body origin
  Vec3 torque_B = Vec3::Zero();  //!< [N m]
  Vec3 wind_W = Vec3::Zero();    //!< air velocity [m/s]; linear drag acts on v_B - R^T wind_W
};

struct RigidBodyParams {
  double mass_kg = 3.0;
  //! Inertia about the body origin in B [kg m^2]; symmetric positive definite.
  Mat3 inertia_kgm2 = Vec3(0.12, 0.11, 0.18).asDiagonal();
  double gravity_mps2 = 9.81;                 //!< along world -z; 0 disables gravity
  double linear_drag_N_per_mps = 0.5;         //!< c_v >= 0, per body axis, isotropic
  double angular_drag_Nm_per_radps = 0.05;    //!< c_w >= 0, isotropic

  //! Every problem, each naming the field and its value; empty when usable.
  std::vector<std::string> validate() const;
};

//! Time derivative of a RigidBodyState; q_dot holds Eigen's coefficient order (x, y, z, w).
struct RigidBodyDerivative {
  Vec3 p_dot_W = Vec3::Zero();
  Eigen::Vector4d q_dot = Eigen::Vector4d::Zero();
  Vec3 v_dot_B = Vec3::Zero();
  Vec3 omega_dot_B = Vec3::Zero();
};

class RigidBody {
 public:
  //! Throws std::invalid_argument listing every problem of `params`.
  explicit RigidBody(const RigidBodyParams& params);

  //! One step of dt_s [s] by classical fourth-order Runge-Kutta (stages at t, t+h/2, t+h/2,
  //! t+h, weights 1/6, 1/3, 1/3, 1/6; local error O(h^5)) with wrench_B and `disturbance`
  //! held constant over the step (wrench_B is fixed in the body, so it turns with it). The
  //! quaternion is renormalised at the end of the step; stage quaternions are normalised only
  //! to form R. dt_s <= 0 or non-finite returns `x` unchanged. No allocation, no throw.
  RigidBodyState step(const RigidBodyState& x, const Wrench& wrench_B, double dt_s,
                      const Disturbance& disturbance = {}) const;

  //! The Newton-Euler right-hand side above at state x (q need not be unit).
  RigidBodyDerivative derivative(const RigidBodyState& x, const Wrench& wrench_B,
                                 const Disturbance& disturbance = {}) const;

  //! 0.5 m |v|^2 + 0.5 omega^T J omega [J] (no potential energy).
  double kinetic_energy_J(const RigidBodyState& x) const;
  //! R J omega_B [kg m^2/s], the angular momentum about the centre of mass in W.
  Vec3 angular_momentum_W(const RigidBodyState& x) const;

  const RigidBodyParams& params() const { return params_; }
  const Mat3& inertia_inverse() const { return inertia_inv_; }

 private:
  RigidBodyParams params_;
  Mat3 inertia_inv_;
};

}  // namespace omnidwa::sim
