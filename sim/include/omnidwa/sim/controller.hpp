#pragma once
// The low-level velocity controller of the simulated vehicle: tracks a commanded BODY twist
// (geometry.hpp) with a PI law on the body-frame acceleration plus model feed-forward.
//   a*     = sat(Kp_v (v* - v) + Ki_v int(v* - v))           (|a*| <= max_linear_accel_mps2)
//   alpha* = sat(Kp_w (w* - w) + Ki_w int(w* - w))           (|alpha*| <= max_angular_accel)
//   F_B    = m a* + m w x v - R^T m g_W + c_v v              (Coriolis, gravity, drag)
//   tau_B  = J alpha* + w x J w + c_w w                      (gyroscopic, drag)
// m, J, g, c_v, c_w are the controller's model of the body (by default the true values).
// With a perfect model and no actuator lag each axis is the first-order loop v' = Kp (v*-v)
// (time constant 1/Kp); the 30 ms motor lag makes it a well damped second-order loop.
// Saturation is by norm (the direction of a* is kept). Anti-windup: each integrator's
// contribution is clamped to max_integral_*, and integration stops while a* (alpha*) is
// saturated. There is no derivative term (the command is a step every planner period).
#include <string>
#include <vector>

#include "omnidwa/geometry.hpp"
#include "omnidwa/sim/rigid_body.hpp"

namespace omnidwa::sim {

struct ControllerParams {
  double rate_hz = 250.0;  //!< update rate (the platform's); >= 100
  Vec3 kp_linear_per_s = Vec3::Constant(7.0);
  Vec3 ki_linear_per_s2 = Vec3::Constant(1.5);
  Vec3 kp_angular_per_s = Vec3::Constant(7.0);
  Vec3 ki_angular_per_s2 = Vec3::Constant(1.5);
  //! Norm bounds of the commanded accelerations. 5 and 7 together stay inside the default
  //! omnicopter's 6-D margin (10.26) at every attitude, leaving room for feed-forward terms.
  double max_linear_accel_mps2 = 5.0;
  double max_angular_accel_radps2 = 7.0;
  //! Per-axis bound of |Ki int(e)|, the integrators' share of a* / alpha*.
  double max_integral_linear_accel_mps2 = 2.0;
  double max_integral_angular_accel_radps2 = 2.0;

  std::vector<std::string> validate() const;
};

class VelocityController {
 public:
  //! `model`: the body parameters the controller believes (feed-forward). Throws
  //! std::invalid_argument listing every problem of either struct.
  VelocityController(const ControllerParams& params, const RigidBodyParams& model);

  //! One update: the desired body wrench for `state` and command_B; dt_s [s] is the time
  //! since the previous update (it advances the integrators; <= 0 freezes them). No
  //! allocation, no throw; a non-finite state or command returns the hover feed-forward
  //! for the last finite attitude with the integrators untouched.
  Wrench update(const RigidBodyState& state, const Twist& command_B, double dt_s);

  //! Clears the integrators.
  void reset();
  //! Replaces the gains and bounds from the next update on (integrators kept; issue 15: the
  //! fault-tolerant mode's faster attitude turn). Throws std::invalid_argument listing every
  //! problem of params.validate() (and changes nothing then).
  void set_params(const ControllerParams& params);

  //! The feed-forward-only wrench for a commanded acceleration of zero (trim).
  Wrench trim_wrench(const RigidBodyState& state) const;

  const ControllerParams& params() const { return params_; }
  const Vec3& linear_integral() const { return int_v_; }   //!< int(v* - v) [m]
  const Vec3& angular_integral() const { return int_w_; }  //!< int(w* - w) [rad]
  //! Accelerations commanded by the last update and whether they were saturated.
  const Vec3& accel_command_B() const { return a_cmd_; }
  const Vec3& angular_accel_command_B() const { return alpha_cmd_; }
  bool saturated() const { return saturated_; }

 private:
  Wrench feed_forward(const RigidBodyState& s, const Vec3& a, const Vec3& alpha) const;

  ControllerParams params_;
  RigidBodyParams model_;
  Vec3 int_v_ = Vec3::Zero(), int_w_ = Vec3::Zero();
  Vec3 a_cmd_ = Vec3::Zero(), alpha_cmd_ = Vec3::Zero();
  Quat last_q_ = Quat::Identity();
  bool saturated_ = false;
};

}  // namespace omnidwa::sim
