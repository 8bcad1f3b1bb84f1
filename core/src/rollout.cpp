#include "omnidwa/rollout.hpp"

#include <algorithm>
#include <cmath>

#include "simd_clones.hpp"

namespace omnidwa {

void RolloutBatch::resize(std::size_t n, std::size_t k) {
  count = n;
  poses_per_rollout = k;
  for (auto* a : {&px, &py, &pz, &qw, &qx, &qy, &qz}) a->resize(n * k);
}

void RolloutBatch::set_pose(std::size_t i, std::size_t k, const Pose& T) {
  const std::size_t j = index(i, k);
  px[j] = T.p_W.x();
  py[j] = T.p_W.y();
  pz[j] = T.p_W.z();
  qw[j] = T.q_W_B.w();
  qx[j] = T.q_W_B.x();
  qy[j] = T.q_W_B.y();
  qz[j] = T.q_W_B.z();
}

void compute_rollout(const Pose& T_W_B0, const Twist& xi, const Pose& end_W, double horizon_s,
                     RolloutBatch& rollouts, std::size_t i) {
  const std::size_t K = rollouts.poses_per_rollout;
  const Pose inc = twist_increment(xi, horizon_s / static_cast<double>(K));
  Vec3 p = T_W_B0.p_W;
  Quat q = T_W_B0.q_W_B;
  for (std::size_t k = 0; k + 1 < K; ++k) {
    // T_{k+1} = T_k * inc
    p = p + q * inc.p_W;
    q = q * inc.q_W_B;
    rollouts.set_pose(i, k, {p, q});
  }
  rollouts.set_pose(i, K - 1, end_W);
}

namespace {

// sin and cos of x for |x| <= 1e5 (callers route larger arguments to std::sin/std::cos):
// x = n pi/2 + y with n = round(2x/pi) and y = (x - n P1) - n P1t (P1 holds the leading 33 bits
// of pi/2, so n P1 is exact for |n| < 2^20, and P1t = pi/2 - P1), |y| <= pi/4 + 1e-9; then
// Taylor series to y^17 (sin) and y^16 (cos), whose truncation is < 1e-19 on that interval.
// Straight-line code with selects only, so the loops that call it vectorise.
inline void sin_cos(double x, double& s_out, double& c_out) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kP1 = 1.57079632673412561417e+00;
  constexpr double kP1t = 6.07710050650619224932e-11;
  constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52: (v + kRound) - kRound rounds v to an integer
  const double n = (x * kTwoOverPi + kRound) - kRound;
  const double y = (x - n * kP1) - n * kP1t;
  const double y2 = y * y;
  const double sp = -1.0 / 6.0 + y2 * (1.0 / 120.0 + y2 * (-1.0 / 5040.0 + y2 * (1.0 / 362880.0 + y2 * (-1.0 / 39916800.0 +
                    y2 * (1.0 / 6227020800.0 + y2 * (-1.0 / 1307674368000.0 + y2 * (1.0 / 355687428096000.0)))))));
  const double sy = y + y * y2 * sp;
  const double cp = 1.0 / 24.0 + y2 * (-1.0 / 720.0 + y2 * (1.0 / 40320.0 + y2 * (-1.0 / 3628800.0 + y2 * (1.0 / 479001600.0 +
                    y2 * (-1.0 / 87178291200.0 + y2 * (1.0 / 20922789888000.0))))));
  const double cy = 1.0 + y2 * (-0.5 + y2 * cp);
  // Quadrant q = n mod 4, represented by r = n - 4 round(n/4) in {-2, -1, 0, 1, 2} (+-2 alike):
  // sin x = (sy, cy, -sy, -cy)[q], cos x = (cy, -sy, -cy, sy)[q].
  const double r = n - 4.0 * ((n * 0.25 + kRound) - kRound);
  const bool odd = std::abs(r) == 1.0;
  const double a = odd ? cy : sy, b = odd ? sy : cy;
  s_out = (r < 0.0 || r > 1.5) ? -a : a;
  c_out = (r > 0.5 || r < -1.5) ? -b : b;
}

constexpr std::size_t kBlock = 128;
constexpr double kMaxPolyArg = 1e5;

}  // namespace

// AVX2 and baseline clones (simd_clones.hpp): the same doubles either way.
OMNIDWA_SIMD_CLONES void compute_end_poses(const Pose& T_W_B0, const TwistBatch& twists, double horizon_s,
                                           std::size_t first, std::size_t last, EndPoses* out,
                                           RolloutBatch* rollouts) {
  const double H = horizon_s;
  const double p0x = T_W_B0.p_W.x(), p0y = T_W_B0.p_W.y(), p0z = T_W_B0.p_W.z();
  const double q0w = T_W_B0.q_W_B.w(), q0x = T_W_B0.q_W_B.x(), q0y = T_W_B0.q_W_B.y(), q0z = T_W_B0.q_W_B.z();
  alignas(64) double th2[kBlock], hh[kBlock], inv[kBlock], sn[kBlock], cs[kBlock];
  alignas(64) double ox[kBlock], oy[kBlock], oz[kBlock], ow[kBlock], oqx[kBlock], oqy[kBlock], oqz[kBlock];
  for (std::size_t b0 = first; b0 < last; b0 += kBlock) {
    const std::size_t m = std::min(kBlock, last - b0);
    const double* wx = twists.v[3].data() + b0;
    const double* wy = twists.v[4].data() + b0;
    const double* wz = twists.v[5].data() + b0;
    const double* vx = twists.v[0].data() + b0;
    const double* vy = twists.v[1].data() + b0;
    const double* vz = twists.v[2].data() + b0;
    for (std::size_t j = 0; j < m; ++j) {
      const double fx = wx[j] * H, fy = wy[j] * H, fz = wz[j] * H;
      const double t2 = fx * fx + fy * fy + fz * fz;
      const double t = std::sqrt(t2);
      th2[j] = t2;
      inv[j] = 1.0 / (t2 < 1e-6 ? 1.0 : t);
      hh[j] = 0.5 * t;
    }
    double hmax = 0.0;
    for (std::size_t j = 0; j < m; ++j) hmax = std::max(hmax, hh[j]);
    for (std::size_t j = 0; j < m; ++j) sin_cos(hh[j], sn[j], cs[j]);
    if (hmax > kMaxPolyArg)
      for (std::size_t j = 0; j < m; ++j)
        if (hh[j] > kMaxPolyArg) sn[j] = std::sin(hh[j]), cs[j] = std::cos(hh[j]);
    for (std::size_t j = 0; j < m; ++j) {
      // twist_increment (geometry.cpp): the same formulas, with this file's sine and cosine.
      const double fx = wx[j] * H, fy = wy[j] * H, fz = wz[j] * H;
      const double rx = vx[j] * H, ry = vy[j] * H, rz = vz[j] * H;
      const double t2 = th2[j], t = 2.0 * hh[j], iv = inv[j], s = sn[j], c = cs[j];
      const bool small = t2 < 1e-6;  // theta < 1e-3: series, as twist_increment
      const double k = small ? 0.5 - t2 / 48.0 + t2 * t2 / 3840.0 : s * iv;
      const double w = small ? 1.0 - t2 / 8.0 + t2 * t2 / 384.0 : c;
      const double A = small ? 0.5 - t2 / 24.0 + t2 * t2 / 720.0 : 2.0 * k * k;
      const double B = small ? 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0 : (t - 2.0 * s * c) * (iv * iv * iv);
      // c1 = phi x rho, c2 = phi x c1, p_inc = rho + A c1 + B c2
      const double c1x = fy * rz - fz * ry, c1y = fz * rx - fx * rz, c1z = fx * ry - fy * rx;
      const double c2x = fy * c1z - fz * c1y, c2y = fz * c1x - fx * c1z, c2z = fx * c1y - fy * c1x;
      const double px = rx + A * c1x + B * c2x, py = ry + A * c1y + B * c2y, pz = rz + A * c1z + B * c2z;
      const double qw = w, qx = k * fx, qy = k * fy, qz = k * fz;
      // p = p0 + q0 p_inc q0^-1: u = 2 (q0v x p_inc), p_inc + w0 u + q0v x u
      const double ux = 2.0 * (q0y * pz - q0z * py), uy = 2.0 * (q0z * px - q0x * pz), uz = 2.0 * (q0x * py - q0y * px);
      ox[j] = p0x + (px + q0w * ux + (q0y * uz - q0z * uy));
      oy[j] = p0y + (py + q0w * uy + (q0z * ux - q0x * uz));
      oz[j] = p0z + (pz + q0w * uz + (q0x * uy - q0y * ux));
      // q = q0 q_inc (Hamilton product)
      ow[j] = q0w * qw - q0x * qx - q0y * qy - q0z * qz;
      oqx[j] = q0w * qx + q0x * qw + q0y * qz - q0z * qy;
      oqy[j] = q0w * qy - q0x * qz + q0y * qw + q0z * qx;
      oqz[j] = q0w * qz + q0x * qy - q0y * qx + q0z * qw;
    }
    if (out) {
      std::copy(ox, ox + m, out->px.begin() + static_cast<std::ptrdiff_t>(b0));
      std::copy(oy, oy + m, out->py.begin() + static_cast<std::ptrdiff_t>(b0));
      std::copy(oz, oz + m, out->pz.begin() + static_cast<std::ptrdiff_t>(b0));
      std::copy(ow, ow + m, out->qw.begin() + static_cast<std::ptrdiff_t>(b0));
      std::copy(oqx, oqx + m, out->qx.begin() + static_cast<std::ptrdiff_t>(b0));
      std::copy(oqy, oqy + m, out->qy.begin() + static_cast<std::ptrdiff_t>(b0));
      std::copy(oqz, oqz + m, out->qz.begin() + static_cast<std::ptrdiff_t>(b0));
    }
    if (rollouts) {
      const std::size_t K = rollouts->poses_per_rollout;
      for (std::size_t j = 0; j < m; ++j) {
        const std::size_t idx = (b0 + j) * K + K - 1;
        rollouts->px[idx] = ox[j];
        rollouts->py[idx] = oy[j];
        rollouts->pz[idx] = oz[j];
        rollouts->qw[idx] = ow[j];
        rollouts->qx[idx] = oqx[j];
        rollouts->qy[idx] = oqy[j];
        rollouts->qz[idx] = oqz[j];
      }
    }
  }
}

void compute_rollouts(const Pose& T_W_B0, const TwistBatch& twists, double horizon_s,
                      RolloutBatch& rollouts, std::size_t first, std::size_t last) {
  rollouts.horizon_s = horizon_s;
  compute_end_poses(T_W_B0, twists, horizon_s, first, last, nullptr, &rollouts);
  for (std::size_t i = first; i < last; ++i)
    compute_rollout(T_W_B0, twists.get(i), rollouts.end_pose(i), horizon_s, rollouts, i);
}

}  // namespace omnidwa
