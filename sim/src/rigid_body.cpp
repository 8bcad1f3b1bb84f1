#include "omnidwa/sim/rigid_body.hpp"
#include "omnidwa/validation.hpp"

#include <Eigen/Cholesky>
#include <charconv>
#include <cmath>

#include "omnidwa/vehicle.hpp"

namespace omnidwa::sim {
namespace {


// Flat RK4 state: position, quaternion coefficients (x, y, z, w), v_B, omega_B.
struct Flat {
  Vec3 p;
  Eigen::Vector4d q;
  Vec3 v;
  Vec3 w;
};

RigidBodyState to_state(const Flat& f) {
  RigidBodyState s;
  s.T_W_B.p_W = f.p;
  s.T_W_B.q_W_B.coeffs() = f.q;
  s.v_B = f.v;
  s.omega_B = f.w;
  return s;
}

Flat advanced(const Flat& f, const RigidBodyDerivative& d, double h) {
  return {f.p + h * d.p_dot_W, f.q + h * d.q_dot, f.v + h * d.v_dot_B, f.w + h * d.omega_dot_B};
}

}  // namespace

std::vector<std::string> RigidBodyParams::validate() const {
  std::vector<std::string> p;
  if (!std::isfinite(mass_kg) || mass_kg <= 0.0)
    p.push_back("body.mass_kg must be finite and > 0, got " + format_number(mass_kg));
  if (!inertia_kgm2.allFinite()) {
    p.push_back("body.inertia_kgm2 must be finite");
  } else {
    const double asym = (inertia_kgm2 - inertia_kgm2.transpose()).cwiseAbs().maxCoeff();
    if (asym > 1e-12 * (1.0 + inertia_kgm2.cwiseAbs().maxCoeff()))
      p.push_back("body.inertia_kgm2 must be symmetric, got max |J - J^T| = " + format_number(asym));
    const Eigen::LLT<Mat3> llt(inertia_kgm2);
    if (llt.info() != Eigen::Success || inertia_kgm2.diagonal().minCoeff() <= 0.0)
      p.push_back("body.inertia_kgm2 must be positive definite, got diagonal (" +
                  format_number(inertia_kgm2(0, 0)) + ", " + format_number(inertia_kgm2(1, 1)) + ", " +
                  format_number(inertia_kgm2(2, 2)) + ")");
  }
  if (!std::isfinite(gravity_mps2) || gravity_mps2 < 0.0)
    p.push_back("body.gravity_mps2 must be finite and >= 0, got " + format_number(gravity_mps2));
  if (!std::isfinite(linear_drag_N_per_mps) || linear_drag_N_per_mps < 0.0)
    p.push_back("body.linear_drag_N_per_mps must be finite and >= 0, got " +
                format_number(linear_drag_N_per_mps));
  if (!std::isfinite(angular_drag_Nm_per_radps) || angular_drag_Nm_per_radps < 0.0)
    p.push_back("body.angular_drag_Nm_per_radps must be finite and >= 0, got " +
                format_number(angular_drag_Nm_per_radps));
  return p;
}

RigidBody::RigidBody(const RigidBodyParams& params) : params_(params) {
  throw_if_invalid(params_.validate(), "RigidBodyParams");
  inertia_inv_ = params_.inertia_kgm2.inverse();
}

RigidBodyDerivative RigidBody::derivative(const RigidBodyState& x, const Wrench& wrench_B,
                                          const Disturbance& d) const {
  const double m = params_.mass_kg;
  const Mat3& J = params_.inertia_kgm2;
  const Quat q = x.T_W_B.q_W_B.normalized();
  const Mat3 R = q.toRotationMatrix();
  const Mat3 Rt = R.transpose();
  const Vec3 g_W(0.0, 0.0, -params_.gravity_mps2);
  const Vec3& v = x.v_B;
  const Vec3& w = x.omega_B;

  RigidBodyDerivative out;
  out.p_dot_W = R * v;
  const Vec3 force_B = wrench_B.force_B + Rt * (m * g_W + d.force_W) -
                       params_.linear_drag_N_per_mps * (v - Rt * d.wind_W);
  out.v_dot_B = force_B / m - w.cross(v);
  const Vec3 torque_B =
      wrench_B.torque_B + d.torque_B - params_.angular_drag_Nm_per_radps * w - w.cross(J * w);
  out.omega_dot_B = inertia_inv_ * torque_B;
  // dq/dt = 0.5 q (x) (0, w), on the unnormalised stage quaternion (RK4 consistency).
  const Quat& qs = x.T_W_B.q_W_B;
  const Quat qd = qs * Quat(0.0, w.x(), w.y(), w.z());
  out.q_dot = 0.5 * qd.coeffs();
  return out;
}

RigidBodyState RigidBody::step(const RigidBodyState& x, const Wrench& wrench_B, double dt_s,
                               const Disturbance& d) const {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return x;
  const double h = dt_s;
  const Flat f0{x.T_W_B.p_W, x.T_W_B.q_W_B.coeffs(), x.v_B, x.omega_B};
  const RigidBodyDerivative k1 = derivative(x, wrench_B, d);
  const RigidBodyDerivative k2 = derivative(to_state(advanced(f0, k1, 0.5 * h)), wrench_B, d);
  const RigidBodyDerivative k3 = derivative(to_state(advanced(f0, k2, 0.5 * h)), wrench_B, d);
  const RigidBodyDerivative k4 = derivative(to_state(advanced(f0, k3, h)), wrench_B, d);
  const double c = h / 6.0;
  Flat f1;
  f1.p = f0.p + c * (k1.p_dot_W + 2.0 * k2.p_dot_W + 2.0 * k3.p_dot_W + k4.p_dot_W);
  f1.q = f0.q + c * (k1.q_dot + 2.0 * k2.q_dot + 2.0 * k3.q_dot + k4.q_dot);
  f1.v = f0.v + c * (k1.v_dot_B + 2.0 * k2.v_dot_B + 2.0 * k3.v_dot_B + k4.v_dot_B);
  f1.w = f0.w + c * (k1.omega_dot_B + 2.0 * k2.omega_dot_B + 2.0 * k3.omega_dot_B + k4.omega_dot_B);
  f1.q.normalize();
  return to_state(f1);
}

double RigidBody::kinetic_energy_J(const RigidBodyState& x) const {
  return 0.5 * params_.mass_kg * x.v_B.squaredNorm() +
         0.5 * x.omega_B.dot(params_.inertia_kgm2 * x.omega_B);
}

Vec3 RigidBody::angular_momentum_W(const RigidBodyState& x) const {
  return x.T_W_B.q_W_B.normalized() * (params_.inertia_kgm2 * x.omega_B);
}

}  // namespace omnidwa::sim
