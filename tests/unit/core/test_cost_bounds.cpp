// Lower bounds of the cost terms (cost_bounds.hpp): every bound must be <= the exact term of
// cost_terms.hpp for the same end pose, rounding included, and tight enough to be useful.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "omnidwa/cost_bounds.hpp"
#include "omnidwa/cost_terms.hpp"
#include "omnidwa/obstacle_map.hpp"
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

//! A unit quaternion q with q * axis == dir (up to rounding), rolled by a random angle about dir.
Quat facing(std::mt19937_64& rng, const Vec3& axis, const Vec3& dir) {
  const Quat align = Quat::FromTwoVectors(axis, dir.normalized());
  return (Quat(Eigen::AngleAxisd(uni(rng, -M_PI, M_PI), dir.normalized())) * align).normalized();
}

//! One O_u set and the parameters of eqs. 7 and 8 used with it.
struct Scenario {
  std::string name;
  std::vector<Vec3> pts;
  double r_field = 2.0, d_min = 0.05;
  Vec3 focus = Vec3::Zero();  //!< where end poses concentrate (cluster or shell centre)
};

std::vector<Vec3> box_points(std::mt19937_64& rng, std::size_t n, const Vec3& centre, double half) {
  std::vector<Vec3> p;
  for (std::size_t i = 0; i < n; ++i) p.push_back(centre + test::random_vec(rng, -half, half));
  return p;
}

//! Points at distance r (1 + U(-rel, rel)) from centre: on the r_field sphere of the centre.
std::vector<Vec3> shell_points(std::mt19937_64& rng, std::size_t n, const Vec3& centre, double r, double rel) {
  std::vector<Vec3> p;
  for (std::size_t i = 0; i < n; ++i) p.push_back(centre + random_unit(rng) * (r * (1.0 + uni(rng, -rel, rel))));
  return p;
}

std::vector<Scenario> make_scenarios(std::mt19937_64& rng) {
  std::vector<Scenario> s;
  s.push_back({"empty", {}, 2.0, 0.05, Vec3(0.5, -0.5, 1.0)});
  {
    const Vec3 c = test::random_vec(rng, -2, 2);
    s.push_back({"single", {c}, 2.0, 0.05, c});
  }
  s.push_back({"five_spread", box_points(rng, 5, Vec3::Zero(), 2.0), 2.5, 0.1, Vec3::Zero()});
  s.push_back({"cluster60", box_points(rng, 60, Vec3(1, 1, 0), 0.15), 2.0, 0.05, Vec3(1, 1, 0)});
  s.push_back({"cloud60", box_points(rng, 60, Vec3::Zero(), 3.0), 1.5, 0.05, Vec3::Zero()});
  // > 256 points: cost_clear / cost_face go through the KD-tree (for_each_within, nearest_squared).
  s.push_back({"cluster300", box_points(rng, 300, Vec3(-1, 2, 0.5), 0.25), 2.0, 0.05, Vec3(-1, 2, 0.5)});
  s.push_back({"cloud300", box_points(rng, 300, Vec3::Zero(), 4.0), 2.0, 0.2, Vec3::Zero()});
  {
    // Every point within 1e-9 relative of r_field from the focus: the strict d^2 < r^2 rule
    // of eq. 7 decides point by point at the focus.
    const Vec3 c(0.3, 0.2, -0.1);
    s.push_back({"shell300", shell_points(rng, 300, c, 2.0, 1e-9), 2.0, 0.05, c});
    s.push_back({"shell60", shell_points(rng, 60, c, 1.5, 1e-6), 1.5, 0.05, c});
  }
  {
    // Coincident points: 30 copies of A, 20 of B 1 cm away, 10 near them.
    const Vec3 A(0.7, -0.4, 0.2), B = A + Vec3(0.01, 0, 0);
    std::vector<Vec3> p(30, A);
    p.insert(p.end(), 20, B);
    for (int i = 0; i < 10; ++i) p.push_back(A + test::random_vec(rng, -0.2, 0.2));
    s.push_back({"coincident60", p, 2.0, 0.05, A});
    s.push_back({"coincident300", std::vector<Vec3>(300, B), 1.0, 0.05, B});
  }
  {
    auto p = box_points(rng, 150, Vec3(2, 0, 0), 0.2);
    const auto q = box_points(rng, 150, Vec3::Zero(), 3.0);
    p.insert(p.end(), q.begin(), q.end());
    s.push_back({"mixed300", p, uni(rng, 0.7, 3.0), uni(rng, 0.02, 0.2), Vec3(2, 0, 0)});
  }
  return s;
}

//! An end position for scenario s: spread, inside the cluster, exactly at a point, on the
//! r_field sphere of a point, at the focus, or closer than d_min to a point.
Vec3 sample_position(std::mt19937_64& rng, const Scenario& s) {
  const int kind = std::uniform_int_distribution<int>(0, 5)(rng);
  if (s.pts.empty() || kind == 0) return s.focus + test::random_vec(rng, -(s.r_field + 1.0), s.r_field + 1.0);
  const Vec3& o = s.pts[std::uniform_int_distribution<std::size_t>(0, s.pts.size() - 1)(rng)];
  switch (kind) {
    case 1: return o + test::random_vec(rng, -0.3, 0.3);
    case 2: return o;
    case 3: return o + random_unit(rng) * (s.r_field * (1.0 + uni(rng, -1e-6, 1e-6)));
    case 4: return s.focus + test::random_vec(rng, -1e-3, 1e-3);
    default: return o + random_unit(rng) * log_uni(rng, -9, -3);
  }
}

//! An orientation: random, or the camera axis pointing at / away from the set's centroid
//! (exactly, or tilted by up to 0.5 rad), or equal to +-q_goal.
Quat sample_orientation(std::mt19937_64& rng, const Scenario& s, const Vec3& p, const Vec3& axis, const Quat& q_goal) {
  const int kind = std::uniform_int_distribution<int>(0, 4)(rng);
  Vec3 c = s.focus;
  if (!s.pts.empty()) {
    c = Vec3::Zero();
    for (const Vec3& o : s.pts) c += o;
    c /= static_cast<double>(s.pts.size());
  }
  const Vec3 d = c - p;
  switch (kind) {
    case 1:
      if (d.norm() > 1e-6) return facing(rng, axis, d);
      break;
    case 2:
      if (d.norm() > 1e-6) return facing(rng, axis, -d);
      break;
    case 3:
      if (d.norm() > 1e-6) {
        const Quat tilt(Eigen::AngleAxisd(uni(rng, 0.0, 0.5), random_unit(rng)));
        return (tilt * facing(rng, axis, -d)).normalized();
      }
      break;
    case 4: return std::uniform_int_distribution<int>(0, 1)(rng) ? q_goal : Quat(-q_goal.coeffs());
    default: break;
  }
  return test::random_quat(rng);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// eq. 5

TEST(CostBounds, HeadBoundBelowExactForAllAngles) {
  std::mt19937_64 rng(0x4EAD0001);
  int n_tight = 0;
  for (int i = 0; i < 40000; ++i) {
    const Quat g = test::random_quat(rng);
    const Vec3 axis = random_unit(rng);
    double angle;
    switch (i % 5) {
      case 0: angle = log_uni(rng, -9, -3); break;               // tiny: 1e-9 .. 1e-3 rad
      case 1: angle = uni(rng, 0.0, M_PI); break;                // anywhere
      case 2: angle = M_PI - log_uni(rng, -9, -3); break;        // near pi
      case 3: angle = (i % 2) ? M_PI : 0.0; break;               // exactly pi, exactly 0
      default: angle = log_uni(rng, -3, std::log10(M_PI)); break;
    }
    Quat q = g * Quat(Eigen::AngleAxisd(angle, axis));
    if (i % 3 == 0) q = Quat(-q.coeffs());  // double cover: the same rotation
    const double lb = cost_head_lower_bound(q, g), ex = cost_head(q, g);
    ASSERT_GE(lb, 0.0) << i;
    ASSERT_LE(lb, ex) << "angle " << angle << " lb " << lb << " exact " << ex;
    // Tightness. With u = |q . g| = cos(t), t = angle / 2: lb = 2 sqrt(2 (1 - cos t)) = 4 sin(t/2),
    // exact = 2 t, lb / exact = 2 sin(t/2) / t = sin(angle/4) / (angle/4), decreasing in the
    // angle, smallest at pi:
    // sin(pi/4) / (pi/4) = 0.70711 / 0.78540 = 0.90032 (2 sqrt 2 vs pi). Both sides are computed
    // from the same rounded u, so the ratio holds even when 1 - u is a few ulp.
    ASSERT_GE(lb, 0.9003 * ex) << "angle " << angle;
    if (ex > 0.0 && ex < 1e-3) {
      // Small angles: sin(x)/x >= 1 - x^2/6 with x = angle/4 <= 2.5e-4: ratio >= 1 - 1.1e-8,
      // times (1 - 1e-9): lb >= (1 - 2e-8) exact.
      ASSERT_GE(lb, (1.0 - 2e-8) * ex) << "angle " << angle;
      ++n_tight;
    }
  }
  // The tiny-angle cases above 1e-8 rad give a nonzero exact angle (u < 1 after rounding).
  EXPECT_GT(n_tight, 4000);
}

TEST(CostBounds, HeadBoundBelowExactForSmallestAngles) {
  // The smallest nonzero angles: u = q . identity = 1 - k 2^-53 for k = 1 .. 20000 (u is
  // exact: q = (u, sqrt(1 - u^2), 0, 0) dotted with the identity is q.w). Then
  // 2 acos(u) = 2 sqrt(2 k 2^-53) (1 + k 2^-53 / 12 + ...) and the bound
  // 2 sqrt(2 (1 - u)) (1 - 1e-9): the true gap is only ~1e-17 relative below 1e-12, so the
  // (1 - 1e-9) factor is what keeps the rounded bound below the rounded acos.
  for (int k = 1; k <= 20000; ++k) {
    const double u = 1.0 - k * std::ldexp(1.0, -53);
    const Quat q(u, std::sqrt((1.0 - u) * (1.0 + u)), 0.0, 0.0);
    ASSERT_EQ(q.dot(Quat::Identity()), u);
    const double lb = cost_head_lower_bound(q, Quat::Identity()), ex = cost_head(q, Quat::Identity());
    ASSERT_GT(ex, 0.0);
    ASSERT_LE(lb, ex) << "k " << k;
    ASSERT_GE(lb, ex * (1.0 - 2e-9)) << "k " << k;  // and tight: sqrt(2 d) / acos(1 - d) = 1 - d/12
  }
}

TEST(CostBounds, HeadBoundHandValues) {
  // Same orientation: u = |g . g| = 4 * 0.25 = 1 exactly (a quaternion whose norm is exactly 1
  // in double; a rounded one gives u = 1 - 2^-53 and both sides ~4e-8) -> 0 = 0.
  const Quat g(0.5, -0.5, 0.5, 0.5);
  EXPECT_EQ(cost_head(g, g), 0.0);
  EXPECT_EQ(cost_head_lower_bound(g, g), 0.0);
  // 90 deg about z from identity: u = cos(pi/4) = 0.70711; exact pi/2 = 1.5708;
  // bound 2 sqrt(2 (1 - 0.70711)) = 2 * 0.76537 = 1.53073 (= 4 sin(pi/8)).
  const Quat q90(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
  EXPECT_NEAR(cost_head_lower_bound(Quat::Identity(), q90), 4.0 * std::sin(M_PI / 8), 1e-8);
  EXPECT_NEAR(cost_head(Quat::Identity(), q90), M_PI / 2, 1e-12);
  // 180 deg: u = 0 -> bound 2 sqrt 2 (1 - 1e-9) = 2.8284271, exact pi.
  const Quat q180(Eigen::AngleAxisd(M_PI, Vec3::UnitX()));
  EXPECT_NEAR(cost_head_lower_bound(Quat::Identity(), q180), 2.0 * std::sqrt(2.0), 1e-8);
  EXPECT_LT(cost_head_lower_bound(Quat::Identity(), q180), 2.0 * std::sqrt(2.0));  // the (1 - 1e-9)
}

// ---------------------------------------------------------------------------------------------
// eqs. 7 and 8, scalar and batched, and the batched bound of J

namespace {

//! One O_u set with its end poses and their exact C_clear and C_face, shared by the random
//! property tests below (built once, deterministically, from a fixed seed).
struct RandomCase {
  Scenario s;
  std::unique_ptr<KdTreeMap> map;
  Vec3 axis;
  Quat q_goal;
  EndPoses ends;
  std::vector<double> exact_clear, exact_face;
};

constexpr std::size_t kPosesPerSet = 2500;  // x 12 sets = 30,000 end poses

const std::vector<RandomCase>& random_cases() {
  static const std::vector<RandomCase> cases = [] {
    std::mt19937_64 rng(0xB0C1EA40);
    std::vector<RandomCase> out;
    for (Scenario& s : make_scenarios(rng)) {
      RandomCase c;
      c.s = std::move(s);
      c.map = std::make_unique<KdTreeMap>(c.s.pts);
      c.axis = random_unit(rng);
      c.q_goal = test::random_quat(rng);
      c.ends.resize(kPosesPerSet);
      c.exact_clear.resize(kPosesPerSet);
      c.exact_face.resize(kPosesPerSet);
      for (std::size_t i = 0; i < kPosesPerSet; ++i) {
        const Vec3 p = sample_position(rng, c.s);
        const Quat q = sample_orientation(rng, c.s, p, c.axis, c.q_goal);
        c.ends.px[i] = p.x(), c.ends.py[i] = p.y(), c.ends.pz[i] = p.z();
        c.ends.qw[i] = q.w(), c.ends.qx[i] = q.x(), c.ends.qy[i] = q.y(), c.ends.qz[i] = q.z();
        c.exact_clear[i] = cost_clear(p, c.map.get(), c.s.r_field, c.s.d_min);
        c.exact_face[i] = cost_face(p, q, c.axis, c.map.get());
      }
      out.push_back(std::move(c));
    }
    return out;
  }();
  return cases;
}

Vec3 position(const EndPoses& e, std::size_t i) { return {e.px[i], e.py[i], e.pz[i]}; }
Quat orientation(const EndPoses& e, std::size_t i) { return Quat(e.qw[i], e.qx[i], e.qy[i], e.qz[i]); }

}  // namespace

TEST(CostBounds, ClearBoundBelowExactOverRandomSets) {
  UnknownCostBounds bounds;  // reused across sets: build() must reset everything
  std::size_t total = 0, positive = 0, kd_positive = 0;
  for (const RandomCase& c : random_cases()) {
    SCOPED_TRACE(c.s.name);
    bounds.build(c.s.pts, c.s.r_field, c.s.d_min);
    // Group count: at most kMaxGroups; single points are not split further. Hand values:
    // 1 point -> 1 group; 5 -> 5 (5 -> 2+3 -> 1+1+1+2 -> 5 singles); >= kMaxGroups -> kMaxGroups.
    EXPECT_EQ(bounds.group_count(), std::min<std::size_t>(c.s.pts.size(), UnknownCostBounds::kMaxGroups));
    for (std::size_t i = 0; i < kPosesPerSet; ++i) {
      const Vec3 p = position(c.ends, i);
      const double lb = bounds.clear_lower_bound(p), ex = c.exact_clear[i];
      ASSERT_GE(lb, 0.0);
      ASSERT_LE(lb, ex) << "p = (" << p.transpose() << ") clear bound " << lb << " exact " << ex;
      positive += lb > 0.0;
      if (c.s.pts.size() > 256) kd_positive += lb > 0.0;
      ++total;
    }
  }
  EXPECT_EQ(total, 12 * kPosesPerSet);
  // Non-trivial: a good share of the bounds are strictly positive, also on the KD-tree sets.
  EXPECT_GT(positive, total / 4) << positive << " of " << total;
  EXPECT_GT(kd_positive, total / 10) << kd_positive << " of " << total;
}

// Issue 16: more groups (up to kMaxGroupsLimit) and the second-order term stay below the
// exact C_clear on the same 30,000 end poses, and are tighter: never below the 8-group
// first-order bound's sum by more than rounding, and on average closer to the exact value.
TEST(CostBounds, FineSecondOrderClearBoundBelowExactAndTighter) {
  UnknownCostBounds coarse, fine, fine1;
  double gap_coarse = 0.0, gap_fine = 0.0;
  std::size_t tighter = 0, total = 0;
  for (const RandomCase& c : random_cases()) {
    SCOPED_TRACE(c.s.name);
    coarse.build(c.s.pts, c.s.r_field, c.s.d_min);
    fine.build(c.s.pts, c.s.r_field, c.s.d_min, UnknownCostBounds::kMaxGroupsLimit, true);
    fine1.build(c.s.pts, c.s.r_field, c.s.d_min, UnknownCostBounds::kMaxGroupsLimit, false);
    EXPECT_EQ(fine.group_count(), std::min<std::size_t>(c.s.pts.size(), UnknownCostBounds::kMaxGroupsLimit));
    for (std::size_t i = 0; i < kPosesPerSet; ++i) {
      const Vec3 p = position(c.ends, i);
      const double lf = fine.clear_lower_bound(p), l1 = fine1.clear_lower_bound(p), ex = c.exact_clear[i];
      ASSERT_LE(lf, ex) << "p = (" << p.transpose() << ") fine bound " << lf << " exact " << ex;
      ASSERT_GE(lf, l1 * (1.0 - 1e-12));  // the second-order term only adds
      gap_coarse += ex - coarse.clear_lower_bound(p);
      gap_fine += ex - lf;
      tighter += lf > l1;
      ++total;
    }
  }
  EXPECT_LT(gap_fine, 0.5 * gap_coarse) << gap_fine << " vs " << gap_coarse;
  EXPECT_GT(tighter, total / 10);
}

TEST(CostBounds, FaceBoundBelowExactOverRandomSets) {
  // One allowance, exactly: cost_face = 1 - n_fwd . v rounds to -2.2e-16 (1 ulp below 0) when
  // the camera points straight at o_min (|n_fwd . v| = 1 + 1 ulp, n_fwd = q * axis is unit only
  // to rounding), while the bound is clamped at 0. That case is accepted only as bound == 0 with
  // the exact term in (-1e-15, 0) (Planner::plan's pruning test adds w_face * 1e-15 for it);
  // every other case must satisfy bound <= exact.
  UnknownCostBounds bounds;
  std::size_t total = 0, positive = 0, kd_positive = 0, below_zero = 0;
  for (const RandomCase& c : random_cases()) {
    SCOPED_TRACE(c.s.name);
    bounds.build(c.s.pts, c.s.r_field, c.s.d_min);
    for (std::size_t i = 0; i < kPosesPerSet; ++i) {
      const Vec3 p = position(c.ends, i);
      const Vec3 n = orientation(c.ends, i) * c.axis;
      const double lb = bounds.face_lower_bound(p, n), ex = c.exact_face[i];
      ASSERT_GE(lb, 0.0);
      ASSERT_GT(ex, -1e-15);
      if (lb == 0.0 && ex < 0.0) {
        ++below_zero;
        continue;
      }
      ASSERT_LE(lb, ex) << "p = (" << p.transpose() << ") n = (" << n.transpose() << ") face bound " << lb
                        << " exact " << ex;
      positive += lb > 0.0;
      if (c.s.pts.size() > 256) kd_positive += lb > 0.0;
      ++total;
    }
  }
  EXPECT_GT(positive, total / 4) << positive << " of " << total;
  EXPECT_GT(kd_positive, total / 10) << kd_positive << " of " << total;
  RecordProperty("exact_face_below_zero", std::to_string(below_zero));
}

TEST(CostBounds, BatchedUnknownBoundsMatchScalar) {
  // L[j] = 0 + 1 * bound to 1e-12 relative (the same expressions, in the same order), and the
  // accumulating form L[j] = base_j + w * bound.
  std::mt19937_64 rng(0xBA7C4);
  UnknownCostBounds bounds;
  for (const RandomCase& c : random_cases()) {
    SCOPED_TRACE(c.s.name);
    bounds.build(c.s.pts, c.s.r_field, c.s.d_min);
    const EndPoses& e = c.ends;
    const std::size_t n = kPosesPerSet;
    std::vector<double> nx(n), ny(n), nz(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 v = orientation(e, i) * c.axis;
      nx[i] = v.x(), ny[i] = v.y(), nz[i] = v.z();
    }
    std::vector<double> Lc(n, 0.0), Lf(n, 0.0), base(n);
    for (auto& b : base) b = uni(rng, -5.0, 5.0);
    std::vector<double> Lc2 = base, Lf2 = base;
    const double w = 3.7;
    bounds.add_clear_lower_bounds(e.px.data(), e.py.data(), e.pz.data(), n, 1.0, Lc.data());
    bounds.add_face_lower_bounds(e.px.data(), e.py.data(), e.pz.data(), nx.data(), ny.data(), nz.data(), n, 1.0,
                                 Lf.data());
    bounds.add_clear_lower_bounds(e.px.data(), e.py.data(), e.pz.data(), n, w, Lc2.data());
    bounds.add_face_lower_bounds(e.px.data(), e.py.data(), e.pz.data(), nx.data(), ny.data(), nz.data(), n, w,
                                 Lf2.data());
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 p = position(e, i), v(nx[i], ny[i], nz[i]);
      const double sc = bounds.clear_lower_bound(p), sf = bounds.face_lower_bound(p, v);
      ASSERT_LE(std::abs(Lc[i] - sc), 1e-12 * sc) << i << " batched clear " << Lc[i] << " scalar " << sc;
      ASSERT_LE(std::abs(Lf[i] - sf), 1e-12 * sf) << i << " batched face " << Lf[i] << " scalar " << sf;
      ASSERT_LE(std::abs(Lc2[i] - (base[i] + w * sc)), 1e-12 * (std::abs(base[i]) + w * sc) + 1e-300) << i;
      ASSERT_LE(std::abs(Lf2[i] - (base[i] + w * sf)), 1e-12 * (std::abs(base[i]) + w * sf) + 1e-300) << i;
    }
  }
}

TEST(CostBounds, LowerBoundsOfJBelowExactWeightedSum) {
  // cost_lower_bounds vs w_goal C_goal + w_head C_head + w_look C_look + w_clear C_clear
  // + w_face C_face (w_path C_path is not bounded; w_path is set but must be ignored). The only
  // allowance is the one of FaceBoundBelowExactOverRandomSets: w_face times the part of C_face
  // below 0 (at most 1 ulp).
  std::mt19937_64 rng(0x10B0D);
  UnknownCostBounds bounds;
  std::size_t checked = 0;
  for (const RandomCase& rc : random_cases()) {
    SCOPED_TRACE(rc.s.name);
    bounds.build(rc.s.pts, rc.s.r_field, rc.s.d_min);
    EndPoses e = rc.ends;
    const std::size_t n = kPosesPerSet;
    for (int trial = 0; trial < 3; ++trial) {
      LowerBoundContext ctx;
      for (double& w : ctx.w) w = (uni(rng, 0, 1) < 0.2) ? 0.0 : uni(rng, 0.0, 50.0);
      ctx.p_goal_W = rc.s.focus + test::random_vec(rng, -3, 3);
      ctx.q_goal_W = rc.q_goal;
      ctx.p_look_W = rc.s.focus + test::random_vec(rng, -3, 3);
      ctx.camera_axis_B = rc.axis;
      ctx.unknown = trial == 2 ? nullptr : &bounds;  // null: C_clear, C_face bounds 0
      // End poses exactly at the look-ahead point (C_look = 0 there) and at the goal.
      e.px[7] = ctx.p_look_W.x(), e.py[7] = ctx.p_look_W.y(), e.pz[7] = ctx.p_look_W.z();
      e.px[8] = ctx.p_goal_W.x(), e.py[8] = ctx.p_goal_W.y(), e.pz[8] = ctx.p_goal_W.z();
      const double kSentinel = std::numeric_limits<double>::quiet_NaN();
      std::vector<double> L(n, kSentinel), Lfull(n, kSentinel);
      const std::size_t first = 5, last = n - 3;
      cost_lower_bounds(ctx, e, first, last, L.data());
      cost_lower_bounds(ctx, e, 0, n, Lfull.data());
      for (std::size_t i = 0; i < n; ++i) {
        if (i < first || i >= last) {
          ASSERT_TRUE(same_bits(L[i], kSentinel)) << "written outside [first, last) at " << i;
          continue;
        }
        // A sample's bound does not depend on the range (block alignment) it is computed in.
        ASSERT_TRUE(same_bits(L[i], Lfull[i])) << i;
        const Vec3 p = position(e, i);
        const Quat q = orientation(e, i);
        const double ec = (i == 7 || i == 8) ? cost_clear(p, rc.map.get(), rc.s.r_field, rc.s.d_min) : rc.exact_clear[i];
        const double ef = (i == 7 || i == 8) ? cost_face(p, q, rc.axis, rc.map.get()) : rc.exact_face[i];
        const double J = ctx.w[0] * cost_goal(p, ctx.p_goal_W) + ctx.w[2] * cost_head(q, ctx.q_goal_W) +
                         ctx.w[3] * cost_look(p, q, rc.axis, ctx.p_look_W) + ctx.w[4] * ec + ctx.w[5] * ef;
        ASSERT_LE(L[i], J + ctx.w[5] * std::max(0.0, -ef)) << "sample " << i << " trial " << trial << " J " << J;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 12u * 3u * (kPosesPerSet - 8));
}

TEST(CostBounds, SinglePointHandValues) {
  // O_u = {(1, 0, 0)}, p = 0, r_field 2, d_min 0.05 (a = 0.0025).
  const std::vector<Vec3> pts{Vec3(1, 0, 0)};
  const BruteForceMap map(pts);
  UnknownCostBounds b;
  b.build(pts, 2.0, 0.05);
  ASSERT_EQ(b.group_count(), 1u);
  // eq. 7: exact 1/1 = 1; bound m/(D^2 + s^2 + a) = 1/(1 + 0 + 0.0025) = 0.997506..., * (1 - 1e-9).
  EXPECT_EQ(cost_clear(Vec3::Zero(), &map, 2.0, 0.05), 1.0);
  EXPECT_NEAR(b.clear_lower_bound(Vec3::Zero()), (1.0 / 1.0025) * (1.0 - 1e-9), 1e-15);
  // At distance 2.5 > r_field: exact 0, bound 0.
  EXPECT_EQ(b.clear_lower_bound(Vec3(-1.5, 0, 0)), 0.0);
  // eq. 8: camera along -x, point along +x: exact 1 - (-1) = 2; the ball has radius ~1e-12,
  // beta ~1e-12, bound 1 - cos(pi - 1e-12) - 1e-9 = 2 - 1e-9.
  const Quat yaw180(Eigen::AngleAxisd(M_PI, Vec3::UnitZ()));
  EXPECT_NEAR(cost_face(Vec3::Zero(), yaw180, Vec3::UnitX(), &map), 2.0, 1e-15);
  EXPECT_NEAR(b.face_lower_bound(Vec3::Zero(), Vec3(-1, 0, 0)), 2.0, 2e-9);
  EXPECT_LT(b.face_lower_bound(Vec3::Zero(), Vec3(-1, 0, 0)), 2.0);
  // Camera along +y: exact 1 - 0 = 1, bound 1 - cos(pi/2 - 1e-12) - 1e-9 = 1 - ~1e-9.
  EXPECT_NEAR(b.face_lower_bound(Vec3::Zero(), Vec3(0, 1, 0)), 1.0, 2e-9);
  // Camera straight at the point: exact 0, alpha = 0 <= beta: bound 0.
  EXPECT_EQ(b.face_lower_bound(Vec3::Zero(), Vec3(1, 0, 0)), 0.0);
  // At the point (inside the ball): bound 0 (exact is 0 there too: o_min at p_S).
  EXPECT_EQ(b.face_lower_bound(Vec3(1, 0, 0), Vec3(0, 1, 0)), 0.0);
}

TEST(CostBounds, CoincidentPointsAtEndPose) {
  // 40 identical points at p: every d = 0 is guarded to d_min = 0.05, exact 40 / 0.0025 = 16000;
  // the bound is 40 / (0 + 0 + 0.0025) (1 - 1e-9) = 16000 (1 - 1e-9): tight to 1e-9, so the
  // margin for the 40 roundings of the exact sum is exercised.
  const Vec3 o(0.123, -4.56, 7.89);
  const std::vector<Vec3> pts(40, o);
  const BruteForceMap map(pts);
  UnknownCostBounds b;
  b.build(pts, 2.0, 0.05);
  const double ex = cost_clear(o, &map, 2.0, 0.05), lb = b.clear_lower_bound(o);
  EXPECT_NEAR(ex, 16000.0, 1e-8);
  EXPECT_LE(lb, ex);
  EXPECT_GE(lb, ex * (1.0 - 2e-9));
}

TEST(CostBounds, ClearBoundTightForDistantCluster) {
  // 60 points in a 0.3 m cube centred D from p along +x; d_min 0.05 m (a = 0.0025).
  // Hand reasoning for the Jensen step (one group; a sum over several groups is at least as
  // tight):
  //   d^2 = |p - o|^2 = D^2 + 2 D x + |o - c|^2, x the offset along the viewing line, uniform
  //   on [-0.15, 0.15]: var(x) = 0.3^2 / 12 = 0.0075.
  //   Harmonic vs arithmetic mean of d^2: 1 - HM/AM ~= var(d^2) / mean(d^2)^2
  //   ~= 4 D^2 var(x) / D^4 = 4 * 0.0075 / 3.24 = 0.93 % at D = 1.8 (1.2 % at D = 1.6).
  //   The d_min guard: max(d^2, a) <= d^2 + a costs a / D^2 = 0.0025 / 3.24 = 0.08 %.
  //   So bound / exact ~= 0.99 > 0.95 -- provided every group is counted, i.e. wholly inside
  //   r_field (|p - c_g| + r_g < r_field). The cube's enclosing ball has radius
  //   0.15 sqrt 3 = 0.26, and any group lies inside the cube, so |p - c_g| + r_g <= D + 0.26:
  //   D = 1.8, r_field = 2.5: 2.06 < 2.5; D = 1.6, r_field = 2: 1.86 < 2. Every point is
  //   within r_field for the exact term too (far corner at most D + 0.26).
  std::mt19937_64 rng(0x71647);
  for (const auto& [D, r_field] : {std::pair{1.8, 2.5}, std::pair{1.6, 2.0}}) {
    double worst = 1.0;
    for (int trial = 0; trial < 50; ++trial) {
      const Vec3 p = test::random_vec(rng, -1, 1);
      const auto pts = box_points(rng, 60, p + Vec3(D, 0, 0), 0.15);
      const KdTreeMap map(pts);
      UnknownCostBounds b;
      b.build(pts, r_field, 0.05);
      const double ex = cost_clear(p, &map, r_field, 0.05), lb = b.clear_lower_bound(p);
      // Exact: 60 points at d in [D - 0.15, D + 0.26]: D = 1.8: 60 / 2.06^2 = 14.1 .. 60 / 1.65^2 = 22.0.
      EXPECT_GT(ex, 60.0 / ((D + 0.26) * (D + 0.26)));
      EXPECT_LT(ex, 60.0 / ((D - 0.15) * (D - 0.15)));
      EXPECT_LE(lb, ex);
      EXPECT_GE(lb, 0.95 * ex) << "D " << D << " trial " << trial << " bound " << lb << " exact " << ex;
      worst = std::min(worst, lb / ex);
    }
    RecordProperty(D > 1.7 ? "worst_clear_ratio_D1.8_rf2.5" : "worst_clear_ratio_D1.6_rf2", sci(worst));
  }
}

TEST(CostBounds, ClearBoundDropsGroupsReachingBeyondField) {
  // D = 1.8 m with r_field = 2 m: every point is within r_field (far corner
  // sqrt(1.95^2 + 0.15^2 + 0.15^2) = 1.962), but groups of the far half of the cube reach
  // |p - c_g| + r_g ~ 1.88 + 0.13 > 2 and contribute 0 by design (a group not wholly inside
  // may hold points the exact term does not count), so the bound is NOT within 5 % here
  // (observed 0.65 .. 0.9 with kMaxGroups = 8). The groups of the near half
  // (x in [1.65, 1.8], |p - c_g| + r_g <= 1.8 + 0.13 < 2 roughly) always count and hold more
  // than half of sum 1/d^2 (they are the closer ones): bound > 0.5 exact.
  std::mt19937_64 rng(0x71648);
  double worst = 1.0;
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 p = test::random_vec(rng, -1, 1);
    const auto pts = box_points(rng, 60, p + Vec3(1.8, 0, 0), 0.15);
    const KdTreeMap map(pts);
    UnknownCostBounds b;
    b.build(pts, 2.0, 0.05);
    const double ex = cost_clear(p, &map, 2.0, 0.05), lb = b.clear_lower_bound(p);
    EXPECT_GT(ex, 60.0 / (1.962 * 1.962));  // all 60 points counted: > 15.59
    EXPECT_LE(lb, ex);
    EXPECT_GT(lb, 0.5 * ex) << trial;
    worst = std::min(worst, lb / ex);
  }
  RecordProperty("worst_clear_ratio", sci(worst));
}

TEST(CostBounds, FaceBoundTightWhenFacingAway) {
  // Same cluster geometry; camera pointing away from the cluster centroid (exactly, or tilted
  // by up to 30 deg). The enclosing ball has radius r <= 0.15 sqrt 3 = 0.26 (about the
  // centroid, a bit more if the centroid is off-centre: use r <= 0.3), D = 1.8:
  // sin(beta) <= 0.3/1.8 = 0.167, beta <= 9.6 deg.
  //   exactly away: alpha = 180 deg, bound 1 - cos(180 - 9.6) = 1 + cos(9.6) = 1.986 >= 1.5;
  //   exact: v within beta of the centroid direction, 1 + cos(angle) >= 1.986 as well (~2).
  //   tilted 30 deg: alpha >= 150, bound >= 1 - cos(140.4) = 1.77 >= 1.5.
  std::mt19937_64 rng(0xFACE);
  const Vec3 axis = Vec3::UnitX();
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 p = test::random_vec(rng, -1, 1);
    const Vec3 dir = random_unit(rng);
    const auto pts = box_points(rng, 60, p + 1.8 * dir, 0.15);
    const KdTreeMap map(pts);
    UnknownCostBounds b;
    b.build(pts, 2.0, 0.05);
    Vec3 c = Vec3::Zero();
    for (const Vec3& o : pts) c += o;
    c /= 60.0;
    Quat q = facing(rng, axis, p - c);
    if (trial % 2) q = (Quat(Eigen::AngleAxisd(uni(rng, 0.0, M_PI / 6), random_unit(rng).cross(p - c).normalized())) * q).normalized();
    const Vec3 n = q * axis;
    const double ex = cost_face(p, q, axis, &map), lb = b.face_lower_bound(p, n);
    EXPECT_LE(lb, ex) << trial;
    EXPECT_GE(lb, 1.5) << trial << " exact " << ex;
    if (trial % 2 == 0) {
      EXPECT_GE(lb, 1.98) << trial;  // exactly away: 1 + cos(beta)
      EXPECT_GE(ex, 1.98) << trial;  // exact ~2
    }
  }
}

TEST(CostBounds, EmptySetGivesZeroBounds) {
  std::mt19937_64 rng(0xE);
  UnknownCostBounds b;
  // Built non-empty first, then rebuilt empty: nothing of the old set may survive.
  b.build(box_points(rng, 60, Vec3::Zero(), 0.2), 2.0, 0.05);
  ASSERT_GT(b.clear_lower_bound(Vec3(0.5, 0, 0)), 0.0);
  b.build({}, 2.0, 0.05);
  EXPECT_EQ(b.group_count(), 0u);
  const BruteForceMap empty_map(std::vector<Vec3>{});
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p = test::random_vec(rng, -3, 3), n = random_unit(rng);
    EXPECT_EQ(b.clear_lower_bound(p), 0.0);
    EXPECT_EQ(b.face_lower_bound(p, n), 0.0);
    EXPECT_EQ(cost_clear(p, &empty_map, 2.0, 0.05), 0.0);  // the exact terms are 0 too
    EXPECT_EQ(cost_face(p, test::random_quat(rng), Vec3::UnitX(), &empty_map), 0.0);
  }
  // Batched: adds exactly 0 (L unchanged), and cost_lower_bounds with the empty set equals
  // cost_lower_bounds without O_u bit for bit.
  EndPoses e;
  e.resize(300);
  for (std::size_t i = 0; i < 300; ++i) {
    const Vec3 p = test::random_vec(rng, -3, 3);
    const Quat q = test::random_quat(rng);
    e.px[i] = p.x(), e.py[i] = p.y(), e.pz[i] = p.z(), e.qw[i] = q.w(), e.qx[i] = q.x(), e.qy[i] = q.y(), e.qz[i] = q.z();
  }
  std::vector<double> L(300, 1.25);
  b.add_clear_lower_bounds(e.px.data(), e.py.data(), e.pz.data(), 300, 5.0, L.data());
  b.add_face_lower_bounds(e.px.data(), e.py.data(), e.pz.data(), e.qx.data(), e.qy.data(), e.qz.data(), 300, 5.0,
                          L.data());
  for (double v : L) EXPECT_EQ(v, 1.25);
  LowerBoundContext with, without;
  with.w = without.w = {1, 2, 3, 4, 5, 6};
  with.unknown = &b;
  std::vector<double> La(300), Lb(300);
  cost_lower_bounds(with, e, 0, 300, La.data());
  cost_lower_bounds(without, e, 0, 300, Lb.data());
  for (std::size_t i = 0; i < 300; ++i) EXPECT_TRUE(same_bits(La[i], Lb[i])) << i;
}

TEST(CostBounds, FaceBoundWhenFacingAwayAlongTangent) {
  // Adversarial geometry for eq. 8's bound, where it is tight: O_u = {(1,0,0), (-1,0,0)}
  // (centroid 0, ball radius 1), p = (1, t, 0). The nearest point (1,0,0) lies exactly on the
  // tangent cone from p to the ball: v = (0,-1,0) is at beta = asin(1/|p|) from d = c - p.
  // n_fwd in the xy-plane at alpha = pi - g from d, on v's side: angle(n, v) = alpha - beta
  // exactly, so the bound 1 - cos(alpha - beta) - 1e-9 equals the exact term minus 1e-9.
  // For g ~ 1e-8, cos(alpha) = -1 + g^2/2 rounds to -1 (or 1 ulp above): sqrt(1 - cos^2 a)
  // returns 0 (or 1.5e-8) instead of sin(a) = g, an absolute error up to ~2e-8, times
  // sin(beta) -- more than the 1e-9 margin.
  // This failed when core took sin_a = sqrt(max(0, 1 - cos_a^2)), ill-conditioned at
  // cos_a = -1 (t = 0.1, g = 2e-8: bound 1.099503718001096 > exact 1.0995036991202551, by
  // 1.9e-8); core now uses sin_a = |n_fwd x d| / D and cos_b = sqrt((D - r)(D + r)) / D.
  const std::vector<Vec3> pts{Vec3(1, 0, 0), Vec3(-1, 0, 0)};
  const KdTreeMap map(pts);
  UnknownCostBounds b;
  b.build(pts, 2.0, 0.05);
  for (double t : {0.1, 0.5}) {
    const Vec3 p(1, t, 0);
    for (double g : {2e-8, 1e-8, 5e-9}) {
      const Quat q(Eigen::AngleAxisd(std::atan2(t, 1.0) - g, Vec3::UnitZ()));
      const Vec3 n = q * Vec3::UnitX();
      const double ex = cost_face(p, q, Vec3::UnitX(), &map);
      // exact = 1 + n_y = 1 + sin(atan2(t, 1) - g): t = 0.1 -> 1.0995037, t = 0.5 -> 1.4472136.
      EXPECT_NEAR(ex, 1.0 + t / std::sqrt(1.0 + t * t), 1e-7);
      EXPECT_LE(b.face_lower_bound(p, n), ex) << std::setprecision(17) << "t " << t << " g " << g << " n = ("
                                              << n.transpose() << ") bound " << b.face_lower_bound(p, n)
                                              << " exact " << ex;
      double L = 0.0;
      b.add_face_lower_bounds(&p.x(), &p.y(), &p.z(), &n.x(), &n.y(), &n.z(), 1, 1.0, &L);
      EXPECT_LE(L, ex) << std::setprecision(17) << "batched, t " << t << " g " << g << " bound " << L << " exact " << ex;
    }
  }
}
}  // namespace OMNIDWA_UNITY_ID
