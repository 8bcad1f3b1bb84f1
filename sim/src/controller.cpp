#include "omnidwa/sim/controller.hpp"
#include "omnidwa/validation.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "omnidwa/vehicle.hpp"

namespace omnidwa::sim {
namespace {


std::string vec(const Vec3& v) { return format_vec(v); }

void check_gain(std::vector<std::string>& p, const char* name, const Vec3& g, bool positive) {
  if (!all_finite(g) || (positive ? g.minCoeff() <= 0.0 : g.minCoeff() < 0.0))
    p.push_back(std::string("controller.") + name + " must be finite and " +
                (positive ? "> 0" : ">= 0") + " per axis, got " + vec(g));
}

void check_positive(std::vector<std::string>& p, const char* name, double v) {
  if (!std::isfinite(v) || v <= 0.0)
    p.push_back(std::string("controller.") + name + " must be finite and > 0, got " + format_number(v));
}

// Integrate e over dt into i, each axis clamped so that |ki_j i_j| <= limit.
Vec3 integrate_clamped(const Vec3& i, const Vec3& e, double dt, const Vec3& ki, double limit) {
  Vec3 out = i + e * dt;
  for (int j = 0; j < 3; ++j) {
    if (ki(j) <= 0.0) continue;
    const double bound = limit / ki(j);
    out(j) = std::clamp(out(j), -bound, bound);
  }
  return out;
}

Vec3 clip_norm(const Vec3& a, double max_norm, bool& clipped) {
  const double n = a.norm();
  clipped = n > max_norm;
  return clipped ? Vec3(a * (max_norm / n)) : a;
}

}  // namespace

std::vector<std::string> ControllerParams::validate() const {
  std::vector<std::string> p;
  if (!std::isfinite(rate_hz) || rate_hz < 100.0)
    p.push_back("controller.rate_hz must be finite and >= 100, got " + format_number(rate_hz));
  check_gain(p, "kp_linear_per_s", kp_linear_per_s, true);
  check_gain(p, "ki_linear_per_s2", ki_linear_per_s2, false);
  check_gain(p, "kp_angular_per_s", kp_angular_per_s, true);
  check_gain(p, "ki_angular_per_s2", ki_angular_per_s2, false);
  check_positive(p, "max_linear_accel_mps2", max_linear_accel_mps2);
  check_positive(p, "max_angular_accel_radps2", max_angular_accel_radps2);
  if (!std::isfinite(max_integral_linear_accel_mps2) || max_integral_linear_accel_mps2 < 0.0)
    p.push_back("controller.max_integral_linear_accel_mps2 must be finite and >= 0, got " +
                format_number(max_integral_linear_accel_mps2));
  if (!std::isfinite(max_integral_angular_accel_radps2) || max_integral_angular_accel_radps2 < 0.0)
    p.push_back("controller.max_integral_angular_accel_radps2 must be finite and >= 0, got " +
                format_number(max_integral_angular_accel_radps2));
  return p;
}

VelocityController::VelocityController(const ControllerParams& params, const RigidBodyParams& model)
    : params_(params), model_(model) {
  std::vector<std::string> p = params_.validate();
  for (auto& e : model_.validate()) p.push_back("controller model: " + e);
  throw_if_invalid(p, "VelocityController");
}

void VelocityController::set_params(const ControllerParams& params) {
  throw_if_invalid(params.validate(), "VelocityController::set_params");
  params_ = params;
}

void VelocityController::reset() {
  int_v_.setZero();
  int_w_.setZero();
  a_cmd_.setZero();
  alpha_cmd_.setZero();
  saturated_ = false;
}

Wrench VelocityController::feed_forward(const RigidBodyState& s, const Vec3& a, const Vec3& alpha) const {
  const double m = model_.mass_kg;
  const Mat3& J = model_.inertia_kgm2;
  const Vec3& v = s.v_B;
  const Vec3& w = s.omega_B;
  const Vec3 g_W(0.0, 0.0, -model_.gravity_mps2);
  const Quat q = s.T_W_B.q_W_B.normalized();
  Wrench out;
  out.force_B = m * a + m * w.cross(v) - q.conjugate() * (m * g_W) + model_.linear_drag_N_per_mps * v;
  out.torque_B = J * alpha + w.cross(J * w) + model_.angular_drag_Nm_per_radps * w;
  return out;
}

Wrench VelocityController::trim_wrench(const RigidBodyState& state) const {
  return feed_forward(state, Vec3::Zero(), Vec3::Zero());
}

Wrench VelocityController::update(const RigidBodyState& s, const Twist& cmd, double dt_s) {
  if (!all_finite(s.T_W_B) || !all_finite(s.v_B) || !all_finite(s.omega_B) || !all_finite(cmd) ||
      !(s.T_W_B.q_W_B.norm() > 0.0)) {
    RigidBodyState hover;
    hover.T_W_B.q_W_B = last_q_;
    a_cmd_.setZero();
    alpha_cmd_.setZero();
    saturated_ = true;
    return trim_wrench(hover);
  }
  last_q_ = s.T_W_B.q_W_B.normalized();
  const double dt = (dt_s > 0.0 && std::isfinite(dt_s)) ? dt_s : 0.0;
  const ControllerParams& P = params_;

  const Vec3 e_v = cmd.v_B - s.v_B;
  const Vec3 iv = integrate_clamped(int_v_, e_v, dt, P.ki_linear_per_s2, P.max_integral_linear_accel_mps2);
  const Vec3 a_raw = P.kp_linear_per_s.cwiseProduct(e_v) + P.ki_linear_per_s2.cwiseProduct(iv);
  bool sat_v = false;
  if (a_raw.norm() <= P.max_linear_accel_mps2) {
    int_v_ = iv;
    a_cmd_ = a_raw;
  } else {  // conditional integration: hold the integrator while saturated
    a_cmd_ = clip_norm(P.kp_linear_per_s.cwiseProduct(e_v) + P.ki_linear_per_s2.cwiseProduct(int_v_),
                       P.max_linear_accel_mps2, sat_v);
    sat_v = true;
  }

  const Vec3 e_w = cmd.omega_B - s.omega_B;
  const Vec3 iw = integrate_clamped(int_w_, e_w, dt, P.ki_angular_per_s2, P.max_integral_angular_accel_radps2);
  const Vec3 al_raw = P.kp_angular_per_s.cwiseProduct(e_w) + P.ki_angular_per_s2.cwiseProduct(iw);
  bool sat_w = false;
  if (al_raw.norm() <= P.max_angular_accel_radps2) {
    int_w_ = iw;
    alpha_cmd_ = al_raw;
  } else {
    alpha_cmd_ = clip_norm(P.kp_angular_per_s.cwiseProduct(e_w) + P.ki_angular_per_s2.cwiseProduct(int_w_),
                           P.max_angular_accel_radps2, sat_w);
    sat_w = true;
  }
  saturated_ = sat_v || sat_w;
  return feed_forward(s, a_cmd_, alpha_cmd_);
}

}  // namespace omnidwa::sim
