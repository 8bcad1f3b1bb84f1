#include "omnidwa/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace omnidwa {

Quat so3_exp(const Vec3& phi) {
  const double theta2 = phi.squaredNorm();
  const double theta = std::sqrt(theta2);
  double w, k;  // q = (cos(theta/2), sin(theta/2)/theta * phi)
  if (theta < 1e-4) {
    // Taylor series; truncation error < theta^6/46080 ~ 2e-28 at theta = 1e-4.
    w = 1.0 - theta2 / 8.0 + theta2 * theta2 / 384.0;
    k = 0.5 - theta2 / 48.0 + theta2 * theta2 / 3840.0;
  } else {
    w = std::cos(0.5 * theta);
    k = std::sin(0.5 * theta) / theta;
  }
  return Quat(w, k * phi.x(), k * phi.y(), k * phi.z());
}

Pose twist_increment(const Twist& xi, double t) {
  const Vec3 phi = xi.omega_B * t;  // rotation vector
  const Vec3 rho = xi.v_B * t;      // translation part of the Lie algebra element
  const double theta2 = phi.squaredNorm();
  // Left Jacobian V = I + A [phi]x + B [phi]x^2, with A = (1 - cos theta)/theta^2 and
  // B = (theta - sin theta)/theta^3; rotation q = (cos(theta/2), sin(theta/2)/theta * phi).
  // All four from one sine and cosine of theta/2 (s, c) and one division:
  // 1 - cos theta = 2 s^2, so A = 2 k^2 with k = s/theta; sin theta = 2 s c.
  double A, B, w, k;
  if (theta2 < 1e-6) {
    // theta < 1e-3: series; the next terms are below 2.5e-23 (A, B: theta^6/40320;
    // w: theta^6/46080; k: theta^6/645120), below double precision.
    A = 0.5 - theta2 / 24.0 + theta2 * theta2 / 720.0;
    B = 1.0 / 6.0 - theta2 / 120.0 + theta2 * theta2 / 5040.0;
    w = 1.0 - theta2 / 8.0 + theta2 * theta2 / 384.0;
    k = 0.5 - theta2 / 48.0 + theta2 * theta2 / 3840.0;
  } else {
    const double theta = std::sqrt(theta2), inv = 1.0 / theta;
    const double h = 0.5 * theta, s = std::sin(h), c = std::cos(h);
    w = c;
    k = s * inv;
    A = 2.0 * k * k;
    B = (theta - 2.0 * s * c) * (inv * inv * inv);
  }
  const Vec3 c1 = phi.cross(rho);
  const Vec3 c2 = phi.cross(c1);
  Pose T;
  T.p_W = rho + A * c1 + B * c2;
  T.q_W_B = Quat(w, k * phi.x(), k * phi.y(), k * phi.z());
  return T;
}

Pose integrate_twist(const Pose& T_W_B0, const Twist& xi, double t) {
  const Pose inc = twist_increment(xi, t);
  Pose T;
  T.p_W = T_W_B0.p_W + T_W_B0.q_W_B * inc.p_W;
  T.q_W_B = T_W_B0.q_W_B * inc.q_W_B;
  return T;
}

double rotation_angle(const Quat& a, const Quat& b) {
  // 2 atan2(|vec(a^-1 b)|, |w(a^-1 b)|): the same angle as 2 acos(|a . b|) but accurate
  // near zero, where acos loses half the digits.
  const Quat d = a.conjugate() * b;
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

bool all_finite(const Vec3& v) { return v.allFinite(); }
bool all_finite(const Quat& q) { return q.coeffs().allFinite(); }
bool all_finite(const Pose& T) { return all_finite(T.p_W) && all_finite(T.q_W_B); }
bool all_finite(const Twist& xi) { return all_finite(xi.v_B) && all_finite(xi.omega_B); }

}  // namespace omnidwa
