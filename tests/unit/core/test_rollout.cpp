// compute_end_poses and compute_rollouts (rollout.hpp): the vectorised closed form with its own
// sine and cosine against integrate_twist (geometry.hpp) and an independent long double
// reference; bit-for-bit consistency between the end-pose and rollout outputs and across
// block splits.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "omnidwa/geometry.hpp"
#include "omnidwa/rollout.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

using test::log_uni;
using test::random_unit;
using test::uni;
using test::same_bits;
using test::sci;

constexpr double kSeriesTheta = 1e-3;  // twist_increment's series threshold on theta = |omega| H

//! A twist with |v| <= 3 m/s and |omega| from one of several magnitude classes for horizon H:
//! 0, ~1e-7, ~1e-4 rad/s, theta = |omega| H just below / just above 1e-3 rad, uniform up to
//! 20 rad/s, log-uniform 1e-9 .. 20 rad/s.
Twist random_twist(std::mt19937_64& rng, double H, int cls) {
  Twist xi;
  xi.v_B = (cls % 4 == 3) ? Vec3(Vec3::Zero()) : Vec3(random_unit(rng) * uni(rng, 0.0, 3.0));
  double w = 0.0;
  switch (cls % 7) {
    case 0: w = 0.0; break;
    case 1: w = 1e-7 * uni(rng, 0.5, 2.0); break;
    case 2: w = 1e-4 * uni(rng, 0.5, 2.0); break;
    case 3: w = kSeriesTheta / H * (1.0 - log_uni(rng, -12, -3)); break;
    case 4: w = kSeriesTheta / H * (1.0 + log_uni(rng, -12, -3)); break;
    case 5: w = uni(rng, 0.0, 20.0); break;
    default: w = log_uni(rng, -9, std::log10(20.0)); break;
  }
  xi.omega_B = random_unit(rng) * w;
  return xi;
}

Pose random_pose(std::mt19937_64& rng) { return {test::random_vec(rng, -10, 10), test::random_quat(rng)}; }

Vec3 end_position(const EndPoses& e, std::size_t i) { return {e.px[i], e.py[i], e.pz[i]}; }
Quat end_orientation(const EndPoses& e, std::size_t i) { return Quat(e.qw[i], e.qx[i], e.qy[i], e.qz[i]); }

//! max |a_c - s b_c| over the four components, minimised over s = +-1 (double cover).
double quat_diff(const Quat& a, const Quat& b) {
  const double plus = (a.coeffs() - b.coeffs()).cwiseAbs().maxCoeff();
  const double minus = (a.coeffs() + b.coeffs()).cwiseAbs().maxCoeff();
  return std::min(plus, minus);
}

//! Independent reference: T0 exp(H xi) in long double (x87, 64-bit mantissa), A and B from
//! 2 sin^2(h) / theta^2 and a Taylor series of (theta - sin theta) / theta^3 below 0.1 rad.
struct RefPose {
  long double p[3], q[4];  // q: w, x, y, z
};
RefPose reference_end_pose(const Pose& T0, const Twist& xi, double H) {
  using L = long double;
  const L h_ = H;
  const L f[3] = {xi.omega_B.x() * h_, xi.omega_B.y() * h_, xi.omega_B.z() * h_};
  const L r[3] = {xi.v_B.x() * h_, xi.v_B.y() * h_, xi.v_B.z() * h_};
  const L t2 = f[0] * f[0] + f[1] * f[1] + f[2] * f[2], t = std::sqrt(t2), h = t / 2;
  L A, B, k, w;
  if (t == 0) {
    A = 0.5L, B = 1.0L / 6, k = 0.5L, w = 1.0L;
  } else {
    const L s = std::sin(h);
    w = std::cos(h);
    k = s / t;
    A = 2 * k * k;  // (1 - cos t) / t^2 = 2 sin^2(t/2) / t^2, no cancellation
    if (t < 0.1L) {
      // (t - sin t)/t^3 = 1/3! - t^2/5! + t^4/7! - ...; truncation after t^12/15! < 1e-36
      L term = 1.0L / 6, sum = 0;
      for (int n = 0; n < 8; ++n) {
        sum += term;
        term *= -t2 / ((2 * n + 4) * (2 * n + 5));
      }
      B = sum;
    } else {
      B = (t - std::sin(t)) / (t2 * t);
    }
  }
  const L c1[3] = {f[1] * r[2] - f[2] * r[1], f[2] * r[0] - f[0] * r[2], f[0] * r[1] - f[1] * r[0]};
  const L c2[3] = {f[1] * c1[2] - f[2] * c1[1], f[2] * c1[0] - f[0] * c1[2], f[0] * c1[1] - f[1] * c1[0]};
  const L pi[3] = {r[0] + A * c1[0] + B * c2[0], r[1] + A * c1[1] + B * c2[1], r[2] + A * c1[2] + B * c2[2]};
  const L qi[4] = {w, k * f[0], k * f[1], k * f[2]};
  const L q0[4] = {T0.q_W_B.w(), T0.q_W_B.x(), T0.q_W_B.y(), T0.q_W_B.z()};
  // R(q0) pi = pi + 2 w0 (v0 x pi) + 2 v0 x (v0 x pi)
  const L u[3] = {q0[2] * pi[2] - q0[3] * pi[1], q0[3] * pi[0] - q0[1] * pi[2], q0[1] * pi[1] - q0[2] * pi[0]};
  const L uu[3] = {q0[2] * u[2] - q0[3] * u[1], q0[3] * u[0] - q0[1] * u[2], q0[1] * u[1] - q0[2] * u[0]};
  RefPose R;
  R.p[0] = T0.p_W.x() + pi[0] + 2 * (q0[0] * u[0] + uu[0]);
  R.p[1] = T0.p_W.y() + pi[1] + 2 * (q0[0] * u[1] + uu[1]);
  R.p[2] = T0.p_W.z() + pi[2] + 2 * (q0[0] * u[2] + uu[2]);
  R.q[0] = q0[0] * qi[0] - q0[1] * qi[1] - q0[2] * qi[2] - q0[3] * qi[3];
  R.q[1] = q0[0] * qi[1] + q0[1] * qi[0] + q0[2] * qi[3] - q0[3] * qi[2];
  R.q[2] = q0[0] * qi[2] - q0[1] * qi[3] + q0[2] * qi[0] + q0[3] * qi[1];
  R.q[3] = q0[0] * qi[3] + q0[1] * qi[2] - q0[2] * qi[1] + q0[3] * qi[0];
  return R;
}

double ref_pos_diff(const RefPose& R, const Vec3& p) {
  double m = 0.0;
  for (int c = 0; c < 3; ++c) m = std::max(m, static_cast<double>(std::abs(R.p[c] - static_cast<long double>(p[c]))));
  return m;
}
double ref_quat_diff(const RefPose& R, const Quat& q) {
  const long double a[4] = {q.w(), q.x(), q.y(), q.z()};
  long double plus = 0, minus = 0;
  for (int c = 0; c < 4; ++c) plus = std::max(plus, std::abs(R.q[c] - a[c])), minus = std::max(minus, std::abs(R.q[c] + a[c]));
  return static_cast<double>(std::min(plus, minus));
}

void expect_same_end_poses(const EndPoses& a, const EndPoses& b, std::size_t n, const std::string& what) {
  for (std::size_t i = 0; i < n; ++i) {
    const bool same = same_bits(a.px[i], b.px[i]) && same_bits(a.py[i], b.py[i]) && same_bits(a.pz[i], b.pz[i]) &&
                      same_bits(a.qw[i], b.qw[i]) && same_bits(a.qx[i], b.qx[i]) && same_bits(a.qy[i], b.qy[i]) &&
                      same_bits(a.qz[i], b.qz[i]);
    ASSERT_TRUE(same) << what << ": sample " << i;
  }
}

}  // namespace

TEST(RolloutEndPoses, MatchIntegrateTwistAndLongDoubleReference) {
  std::mt19937_64 rng(0x2011007);
  constexpr std::size_t kBatch = 1000, kBatches = 34;  // x 3 horizons = 102,000 twists
  double worst_pos = 0, worst_quat = 0, worst_ref_pos = 0, worst_ref_quat = 0;
  std::size_t n_series = 0, n_closed = 0;
  for (double H : {0.2, 1.0, 2.5}) {
    for (std::size_t b = 0; b < kBatches; ++b) {
      const Pose T0 = random_pose(rng);
      TwistBatch tw;
      tw.resize(kBatch);
      for (std::size_t i = 0; i < kBatch; ++i) tw.set(i, random_twist(rng, H, static_cast<int>(i + b)));
      EndPoses e;
      e.resize(kBatch);
      compute_end_poses(T0, tw, H, 0, kBatch, &e, nullptr);
      for (std::size_t i = 0; i < kBatch; ++i) {
        const Twist xi = tw.get(i);
        const Pose want = integrate_twist(T0, xi, H);
        const Vec3 p = end_position(e, i);
        const Quat q = end_orientation(e, i);
        // Position to 1e-13 m scaled by 1 + |v| H (the travelled distance); quaternion components
        // to 1e-14 (up to sign). The two differ only in the sine/cosine (both within ~2 ulp) and
        // the order of operations, so ~1e-15 is expected.
        const double scale = 1.0 + xi.v_B.norm() * H;
        const double dp = (p - want.p_W).cwiseAbs().maxCoeff(), dq = quat_diff(q, want.q_W_B);
        ASSERT_LE(dp, 1e-13 * scale) << "H " << H << " v " << xi.v_B.transpose() << " w " << xi.omega_B.transpose();
        ASSERT_LE(dq, 1e-14) << "H " << H << " w " << xi.omega_B.transpose();
        // The same tolerances against the independent long double closed form (catches an
        // error shared by both double implementations, e.g. in the series).
        const RefPose R = reference_end_pose(T0, xi, H);
        const double rp = ref_pos_diff(R, p), rq = ref_quat_diff(R, q);
        ASSERT_LE(rp, 1e-13 * scale) << "H " << H << " v " << xi.v_B.transpose() << " w " << xi.omega_B.transpose();
        ASSERT_LE(rq, 1e-14) << "H " << H << " w " << xi.omega_B.transpose();
        worst_pos = std::max(worst_pos, dp / scale), worst_quat = std::max(worst_quat, dq);
        worst_ref_pos = std::max(worst_ref_pos, rp / scale), worst_ref_quat = std::max(worst_ref_quat, rq);
        const double theta2 = (xi.omega_B * H).squaredNorm();
        (theta2 < kSeriesTheta * kSeriesTheta ? n_series : n_closed)++;
      }
    }
  }
  // Both branches of the kernel were exercised heavily (classes 0-3 series, 4-6 closed form).
  EXPECT_GT(n_series, 30000u);
  EXPECT_GT(n_closed, 30000u);
  RecordProperty("worst_pos_vs_integrate_twist", sci(worst_pos));
  RecordProperty("worst_quat_vs_integrate_twist", sci(worst_quat));
  RecordProperty("worst_pos_vs_long_double", sci(worst_ref_pos));
  RecordProperty("worst_quat_vs_long_double", sci(worst_ref_quat));
}

TEST(RolloutEndPoses, SeriesThresholdIsContinuous) {
  // theta = |omega| H straddling 1e-3 by 1 ulp-ish: the series (theta < 1e-3) and the closed
  // form (theta >= 1e-3) must agree with the long double reference on both sides.
  std::mt19937_64 rng(0x5E41E5);
  for (double H : {0.2, 1.0, 2.5}) {
    TwistBatch tw;
    constexpr std::size_t n = 400;
    tw.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double rel = (i % 2 ? 1.0 : -1.0) * std::ldexp(1.0, -52 + static_cast<int>(i % 40));
      tw.set(i, {random_unit(rng) * 3.0, random_unit(rng) * (kSeriesTheta / H * (1.0 + rel))});
    }
    const Pose T0 = random_pose(rng);
    EndPoses e;
    e.resize(n);
    compute_end_poses(T0, tw, H, 0, n, &e, nullptr);
    for (std::size_t i = 0; i < n; ++i) {
      const RefPose R = reference_end_pose(T0, tw.get(i), H);
      EXPECT_LE(ref_pos_diff(R, end_position(e, i)), 1e-13 * (1.0 + 3.0 * H)) << i;
      EXPECT_LE(ref_quat_diff(R, end_orientation(e, i)), 1e-14) << i;
    }
  }
}

TEST(RolloutEndPoses, RolloutSlotEqualsEndPosesBitForBit) {
  std::mt19937_64 rng(0x5107);
  for (double H : {0.2, 1.0, 2.5}) {
    for (std::size_t K : {1u, 3u, 10u}) {
      constexpr std::size_t n = 700, first = 13, last = 650;
      TwistBatch tw;
      tw.resize(n);
      for (std::size_t i = 0; i < n; ++i) tw.set(i, random_twist(rng, H, static_cast<int>(i)));
      const Pose T0 = random_pose(rng);
      const double nan = std::numeric_limits<double>::quiet_NaN();
      RolloutBatch rb;
      rb.resize(n, K);
      for (auto* a : {&rb.px, &rb.py, &rb.pz, &rb.qw, &rb.qx, &rb.qy, &rb.qz}) std::fill(a->begin(), a->end(), nan);
      EndPoses e, e_alone;
      e.resize(n), e_alone.resize(n);
      for (auto* a : {&e.px, &e.py, &e.pz, &e.qw, &e.qx, &e.qy, &e.qz}) std::fill(a->begin(), a->end(), nan);
      compute_end_poses(T0, tw, H, first, last, &e, &rb);
      compute_end_poses(T0, tw, H, first, last, &e_alone, nullptr);
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t k = 0; k < K; ++k) {
          const std::size_t j = rb.index(i, k);
          const bool written = i >= first && i < last && k == K - 1;
          if (!written) {
            // Only slot K-1 of [first, last) is written.
            ASSERT_TRUE(std::isnan(rb.px[j]) && std::isnan(rb.qw[j]) && std::isnan(rb.qz[j])) << i << " " << k;
            continue;
          }
          ASSERT_TRUE(same_bits(rb.px[j], e.px[i]) && same_bits(rb.py[j], e.py[i]) && same_bits(rb.pz[j], e.pz[i]) &&
                      same_bits(rb.qw[j], e.qw[i]) && same_bits(rb.qx[j], e.qx[i]) && same_bits(rb.qy[j], e.qy[i]) &&
                      same_bits(rb.qz[j], e.qz[i]))
              << "H " << H << " K " << K << " i " << i;
        }
        if (i < first || i >= last) {
          ASSERT_TRUE(std::isnan(e.px[i]) && std::isnan(e.qz[i])) << "EndPoses written at " << i;
        }
      }
      // Writing the rollout slot as well does not change the EndPoses values.
      for (std::size_t i = first; i < last; ++i) {
        ASSERT_TRUE(same_bits(e.px[i], e_alone.px[i]) && same_bits(e.qw[i], e_alone.qw[i]) &&
                    same_bits(e.qz[i], e_alone.qz[i]));
      }
      // rollouts only (out = null): the same slot values.
      RolloutBatch rb2;
      rb2.resize(n, K);
      compute_end_poses(T0, tw, H, first, last, nullptr, &rb2);
      for (std::size_t i = first; i < last; ++i) {
        const std::size_t j = rb2.index(i, K - 1);
        ASSERT_TRUE(same_bits(rb2.px[j], e.px[i]) && same_bits(rb2.qx[j], e.qx[i]) && same_bits(rb2.qy[j], e.qy[i]));
      }
    }
  }
}

TEST(Rollout, ComputeRolloutsMatchesEndPosesAndIntermediateTimes) {
  std::mt19937_64 rng(0xC0A7);
  std::size_t checked = 0;
  for (double H : {0.2, 1.0, 2.5}) {
    for (std::size_t K : {1u, 2u, 7u, 10u}) {
      constexpr std::size_t n = 2000, first = 100, last = 1900;
      TwistBatch tw;
      tw.resize(n);
      for (std::size_t i = 0; i < n; ++i) tw.set(i, random_twist(rng, H, static_cast<int>(i)));
      const Pose T0 = random_pose(rng);
      RolloutBatch rb;
      rb.resize(n, K);
      const double nan = std::numeric_limits<double>::quiet_NaN();
      for (auto* a : {&rb.px, &rb.py, &rb.pz, &rb.qw, &rb.qx, &rb.qy, &rb.qz}) std::fill(a->begin(), a->end(), nan);
      compute_rollouts(T0, tw, H, rb, first, last);
      ASSERT_EQ(rb.horizon_s, H);
      EndPoses e;
      e.resize(n);
      compute_end_poses(T0, tw, H, first, last, &e, nullptr);
      for (std::size_t i = 0; i < n; ++i) {
        if (i < first || i >= last) {
          for (std::size_t k = 0; k < K; ++k) {
            ASSERT_TRUE(std::isnan(rb.px[rb.index(i, k)])) << "written at " << i;
          }
          continue;
        }
        const Twist xi = tw.get(i);
        // The end pose is compute_end_poses' bit for bit.
        const std::size_t j = rb.index(i, K - 1);
        ASSERT_TRUE(same_bits(rb.px[j], e.px[i]) && same_bits(rb.py[j], e.py[i]) && same_bits(rb.pz[j], e.pz[i]) &&
                    same_bits(rb.qw[j], e.qw[i]) && same_bits(rb.qx[j], e.qx[i]) && same_bits(rb.qy[j], e.qy[i]) &&
                    same_bits(rb.qz[j], e.qz[i]))
            << "H " << H << " K " << K << " i " << i;
        // Poses k < K-1 (products of k+1 increments over H/K) match the closed form at
        // t_k = (k+1) H / K to 1e-12 (K steps of rounding each ~1e-16).
        const double scale = 1.0 + xi.v_B.norm() * H;
        for (std::size_t k = 0; k < K; ++k) {
          const double t_k = H * static_cast<double>(k + 1) / static_cast<double>(K);
          ASSERT_EQ(rb.time(k), t_k);
          const Pose want = integrate_twist(T0, xi, t_k);
          const Pose got = rb.pose(i, k);
          ASSERT_LE((got.p_W - want.p_W).cwiseAbs().maxCoeff(), 1e-12 * scale) << "H " << H << " K " << K << " k " << k;
          ASSERT_LE(quat_diff(got.q_W_B, want.q_W_B), 1e-12) << "H " << H << " K " << K << " k " << k;
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 3u * 1800u * (1 + 2 + 7 + 10));
}

TEST(RolloutEndPoses, BlockSplitsGiveBitIdenticalOutput) {
  // The kernel works in blocks of 128 starting at `first`; each sample must come out the same
  // whatever block (and position in it, vector body or remainder) it falls in.
  std::mt19937_64 rng(0xB10C);
  constexpr std::size_t n = 1000;
  for (double H : {0.2, 1.0, 2.5}) {
    TwistBatch tw;
    tw.resize(n);
    for (std::size_t i = 0; i < n; ++i) tw.set(i, random_twist(rng, H, static_cast<int>(i)));
    // A few huge rotations (|omega| H / 2 > 1e5: std::sin/std::cos path) spread over the blocks.
    for (std::size_t i = 5; i < n; i += 97) tw.set(i, {random_unit(rng), random_unit(rng) * (2.5e5 / H)});
    const Pose T0 = random_pose(rng);
    EndPoses whole;
    whole.resize(n);
    compute_end_poses(T0, tw, H, 0, n, &whole, nullptr);
    auto split = [&](const std::vector<std::size_t>& cuts) {
      EndPoses e;
      e.resize(n);
      for (std::size_t c = 0; c + 1 < cuts.size(); ++c) compute_end_poses(T0, tw, H, cuts[c], cuts[c + 1], &e, nullptr);
      return e;
    };
    expect_same_end_poses(whole, split({0, 37, n}), n, "[0,37)+[37,1000)");
    expect_same_end_poses(whole, split({0, 128, 256, n}), n, "128 blocks");
    expect_same_end_poses(whole, split({0, 1, 2, 3, 130, 131, 999, n}), n, "odd cuts");
    std::vector<std::size_t> singles(n + 1);
    for (std::size_t i = 0; i <= n; ++i) singles[i] = i;
    expect_same_end_poses(whole, split(singles), n, "one sample per call");
    std::vector<std::size_t> rnd{0};
    while (rnd.back() < n) rnd.push_back(std::min(n, rnd.back() + std::uniform_int_distribution<std::size_t>(1, 300)(rng)));
    expect_same_end_poses(whole, split(rnd), n, "random cuts");
    // compute_rollouts split the same way: the same end poses.
    RolloutBatch a, b;
    a.resize(n, 4), b.resize(n, 4);
    compute_rollouts(T0, tw, H, a, 0, n);
    compute_rollouts(T0, tw, H, b, 0, 37);
    compute_rollouts(T0, tw, H, b, 37, n);
    for (std::size_t j = 0; j < n * 4; ++j) {
      ASSERT_TRUE(same_bits(a.px[j], b.px[j]) && same_bits(a.qw[j], b.qw[j]) && same_bits(a.qz[j], b.qz[j])) << j;
    }
  }
}

TEST(RolloutEndPoses, VeryLargeRotationsMatchIntegrateTwist) {
  // |omega| H / 2 from 1e3 to just below 1e5 (own sine, Cody-Waite reduction with n up to
  // 6.4e4) and above 1e5 (std::sin / std::cos), mixed with ordinary twists in one block.
  std::mt19937_64 rng(0x1A56E);
  for (double H : {0.2, 1.0, 2.5}) {
    constexpr std::size_t n = 600;
    TwistBatch tw;
    tw.resize(n);
    std::vector<double> half(n);
    for (std::size_t i = 0; i < n; ++i) {
      double h;  // target |omega| H / 2
      switch (i % 3) {
        case 0: h = log_uni(rng, 3, 5) * (1.0 - 1e-9); break;  // 1e3 .. 1e5, below the cut
        case 1: h = 1e5 * uni(rng, 1.0 + 1e-9, 30.0); break;    // above the cut
        default: h = -1.0; break;                               // ordinary
      }
      const Twist xi = h < 0 ? random_twist(rng, H, static_cast<int>(i)) : Twist{random_unit(rng) * uni(rng, 0, 3), random_unit(rng) * (2.0 * h / H)};
      tw.set(i, xi);
      half[i] = 0.5 * (xi.omega_B * H).norm();
    }
    const Pose T0 = random_pose(rng);
    EndPoses e;
    e.resize(n);
    compute_end_poses(T0, tw, H, 0, n, &e, nullptr);
    std::size_t above = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Twist xi = tw.get(i);
      const Pose want = integrate_twist(T0, xi, H);
      const double dp = (end_position(e, i) - want.p_W).cwiseAbs().maxCoeff();
      const double dq = quat_diff(end_orientation(e, i), want.q_W_B);
      ASSERT_LE(dp, 1e-9) << "H " << H << " |omega| H / 2 = " << half[i];
      ASSERT_LE(dq, 1e-9) << "H " << H << " |omega| H / 2 = " << half[i];
      // In fact the ordinary tolerances hold: below the cut the polynomial sine is still within
      // ~2 ulp (the Cody-Waite product n P1 is exact for n < 2^20); above it both sides call
      // std::sin / std::cos of the same h (observed: positions bit-equal, quaternions within
      // 2.2e-16). Sending the large arguments to the polynomial instead (n > 2^20, n P1 no
      // longer exact) costs ~1e-10 and fails here.
      ASSERT_LE(dp, 1e-13 * (1.0 + xi.v_B.norm() * H)) << "H " << H << " |omega| H / 2 = " << half[i];
      ASSERT_LE(dq, 1e-14) << "H " << H << " |omega| H / 2 = " << half[i];
      above += half[i] > 1e5;
      // The orientation stays unit.
      ASSERT_NEAR(end_orientation(e, i).norm(), 1.0, 1e-14);
    }
    EXPECT_EQ(above, n / 3);
  }
}

TEST(RolloutEndPoses, SineCosineOfHalfAngleAccurate) {
  // xi = (0, (theta/H, 0, 0)) from the identity: q = (cos(theta_e/2), sin(theta_e/2), 0, 0), with
  // theta_e = (theta/H) * H as the kernel forms it (differs from theta by up to 1 ulp, which
  // would move the sine by up to 3.5e-15 at theta = 50: the reference must use theta_e).
  // Reference: x87 long double sinl/cosl (1e-19), rounded. The kernel's w is its cosine (<= 2 ulp
  // = 2.2e-16 for |w| <= 1); its x is sin * (1/theta) * theta (3 more roundings). 4e-16 absolute.
  std::mt19937_64 rng(0x51C0);
  std::vector<double> thetas;
  for (int i = 0; i < 10000; ++i) thetas.push_back(uni(rng, 0.0, 50.0));
  // Quadrant edges of the reduction: theta/2 near multiples of pi/4 and pi/2.
  for (int m = 1; m <= 63; ++m)
    for (double d : {0.0, 1e-15, -1e-15, 1e-12, -1e-12, 1e-8, -1e-8})
      if (m * M_PI / 2 + d <= 50.0) thetas.push_back(m * M_PI / 2 + d);
  const double Hs[3] = {0.2, 1.0, 2.5};
  const std::size_t n = thetas.size();
  double worst = 0.0;
  for (double H : Hs) {
    TwistBatch tw;
    tw.resize(n);
    for (std::size_t i = 0; i < n; ++i) tw.set(i, {Vec3::Zero(), Vec3(thetas[i] / H, 0, 0)});
    EndPoses e;
    e.resize(n);
    compute_end_poses(Pose{}, tw, H, 0, n, &e, nullptr);
    for (std::size_t i = 0; i < n; ++i) {
      const double theta_e = tw.v[3][i] * H;
      const long double h = static_cast<long double>(theta_e) / 2;
      const double c = static_cast<double>(std::cos(h)), s = static_cast<double>(std::sin(h));
      ASSERT_LE(std::abs(e.qw[i] - c), 4e-16) << "theta " << theta_e << " H " << H;
      ASSERT_LE(std::abs(e.qx[i] - s), 4e-16) << "theta " << theta_e << " H " << H;
      ASSERT_EQ(e.qy[i], 0.0);
      ASSERT_EQ(e.qz[i], 0.0);
      // No translation: v = 0 from the origin.
      ASSERT_EQ(e.px[i], 0.0);
      ASSERT_EQ(e.py[i], 0.0);
      ASSERT_EQ(e.pz[i], 0.0);
      worst = std::max({worst, std::abs(e.qw[i] - c), std::abs(e.qx[i] - s)});
    }
  }
  RecordProperty("worst_sincos_abs_error", sci(worst));
}
}  // namespace OMNIDWA_UNITY_ID
