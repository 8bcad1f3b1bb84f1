#include "omnidwa/cost_bounds.hpp"

#include <algorithm>
#include <cmath>

#include "simd_clones.hpp"

namespace omnidwa {

double cost_head_lower_bound(const Quat& q_S, const Quat& q_goal) {
  const double u = std::clamp(std::abs(q_S.dot(q_goal)), 0.0, 1.0);  // as cost_head (eq. 5)
  return 2.0 * std::sqrt(2.0 * (1.0 - u)) * (1.0 - 1e-9);
}

void UnknownCostBounds::build(const std::vector<Vec3>& points, double field_radius_m,
                              double clearance_min_distance_m, std::size_t max_groups, bool second_order) {
  const std::size_t kMaxGroups = std::clamp<std::size_t>(max_groups, 1, kMaxGroupsLimit);
  count_ = 0;
  second_order_ = second_order;
  a_ = clearance_min_distance_m * clearance_min_distance_m;
  empty_ = points.empty();
  if (empty_) return;
  const double a = clearance_min_distance_m * clearance_min_distance_m;
  order_.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) order_[i] = i;
  // Median splits of the widest axis, breadth first, until kMaxGroups ranges (or single points).
  std::pair<std::size_t, std::size_t> ranges[kMaxGroupsLimit];
  std::size_t n_ranges = 1;
  ranges[0] = {0, points.size()};
  while (n_ranges < kMaxGroups) {
    const std::size_t before = n_ranges;
    for (std::size_t g = 0; g < before && n_ranges < kMaxGroups; ++g) {
      const auto [lo, hi] = ranges[g];
      if (hi - lo < 2) continue;
      Vec3 mn = points[order_[lo]], mx = mn;
      for (std::size_t j = lo; j < hi; ++j) mn = mn.cwiseMin(points[order_[j]]), mx = mx.cwiseMax(points[order_[j]]);
      int axis;
      (mx - mn).maxCoeff(&axis);
      const std::size_t mid = lo + (hi - lo) / 2;
      std::nth_element(order_.begin() + static_cast<std::ptrdiff_t>(lo), order_.begin() + static_cast<std::ptrdiff_t>(mid),
                       order_.begin() + static_cast<std::ptrdiff_t>(hi),
                       [&](std::size_t x, std::size_t y) { return points[x][axis] < points[y][axis]; });
      ranges[g] = {lo, mid};
      ranges[n_ranges++] = {mid, hi};
    }
    if (n_ranges == before) break;
  }
  for (std::size_t g = 0; g < n_ranges; ++g) {
    const auto [lo, hi] = ranges[g];
    const double m = static_cast<double>(hi - lo);
    Vec3 c = Vec3::Zero();
    for (std::size_t j = lo; j < hi; ++j) c += points[order_[j]];
    c /= m;
    double s2 = 0.0, r = 0.0;
    for (std::size_t j = lo; j < hi; ++j) {
      const double d2 = (points[order_[j]] - c).squaredNorm();
      s2 += d2;
      r = std::max(r, std::sqrt(d2));
    }
    s2 /= m;
    // Wholly inside r_field: |p - c| + r < r_field, with margins for rounding.
    const double room = field_radius_m * (1.0 - 1e-12) - (r * (1.0 + 1e-12) + 1e-12);
    Group& G = groups_[count_++];
    G.c = c;
    G.m = m;
    G.s2_plus_a = s2 + a;
    G.inside2 = room > 0.0 ? room * room * (1.0 - 1e-12) : -1.0;
    G.r = r * (1.0 + 1e-9) + 1e-12;
    if (second_order) {
      G.cxx = G.cyy = G.czz = G.cxy = G.cxz = G.cyz = G.tx = G.ty = G.tz = G.v = 0.0;
      for (std::size_t j = lo; j < hi; ++j) {
        const Vec3 d = points[order_[j]] - c;
        const double e = d.squaredNorm() - s2;
        G.cxx += d.x() * d.x(), G.cyy += d.y() * d.y(), G.czz += d.z() * d.z();
        G.cxy += d.x() * d.y(), G.cxz += d.x() * d.z(), G.cyz += d.y() * d.z();
        G.tx += d.x() * e, G.ty += d.y() * e, G.tz += d.z() * e;
        G.v += e * e;
      }
      for (double* q : {&G.cxx, &G.cyy, &G.czz, &G.cxy, &G.cxz, &G.cyz, &G.tx, &G.ty, &G.tz, &G.v}) *q /= m;
      G.trace = G.cxx + G.cyy + G.czz;
    }
  }
  ball_c_ = Vec3::Zero();
  for (const Vec3& o : points) ball_c_ += o;
  ball_c_ /= static_cast<double>(points.size());
  ball_r_ = 0.0;
  for (const Vec3& o : points) ball_r_ = std::max(ball_r_, (o - ball_c_).norm());
  ball_r_ = ball_r_ * (1.0 + 1e-12) + 1e-12;
}

double UnknownCostBounds::clear_lower_bound(const Vec3& p_S) const {
  double sum = 0.0;
  for (std::size_t g = 0; g < count_; ++g) {
    const Group& G = groups_[g];
    const double D2 = (p_S - G.c).squaredNorm();
    if (!(D2 < G.inside2)) continue;
    const double mu = D2 + G.s2_plus_a;
    sum += G.m / mu;
    if (second_order_) {
      const Vec3 u = p_S - G.c;
      const double uCu = G.cxx * u.x() * u.x() + G.cyy * u.y() * u.y() + G.czz * u.z() * u.z() +
                         2.0 * (G.cxy * u.x() * u.y() + G.cxz * u.x() * u.z() + G.cyz * u.y() * u.z());
      const double ut = u.x() * G.tx + u.y() * G.ty + u.z() * G.tz;
      const double un = std::sqrt(D2);
      const double tn = std::sqrt(G.tx * G.tx + G.ty * G.ty + G.tz * G.tz);
      const double V = 4.0 * uCu - 4.0 * ut + G.v - 1e-9 * (4.0 * D2 * G.trace + 4.0 * un * tn + G.v);
      const double yh = (un + G.r) * (1.0 + 1e-9);
      const double y_hi = yh * yh + a_;
      if (V > 0.0) sum += G.m * V / (y_hi * y_hi * y_hi);
    }
  }
  return sum * (1.0 - 1e-9);
}

double UnknownCostBounds::face_lower_bound(const Vec3& p_S, const Vec3& n_fwd) const {
  if (empty_) return 0.0;
  const Vec3 d = ball_c_ - p_S;
  const double D = d.norm();
  if (D <= ball_r_ * (1.0 + 1e-9)) return 0.0;
  // Well-conditioned forms: sqrt(1 - x^2) loses half the digits near |x| = 1 (~1e-8 here),
  // more than the margin; cos b = sqrt((D - r)(D + r)) / D and sin a = |n x d| / D do not.
  const double sin_b = ball_r_ / D, cos_b = std::sqrt(std::max(0.0, (D - ball_r_) * (D + ball_r_))) / D;
  const double cos_a = std::clamp(n_fwd.dot(d) / D, -1.0, 1.0), sin_a = std::min(1.0, n_fwd.cross(d).norm() / D);
  if (cos_a >= cos_b) return 0.0;  // alpha <= beta: n_fwd may point at a point of the ball
  // cos(alpha - beta) = cos a cos b + sin a sin b
  return std::max(0.0, 1.0 - (cos_a * cos_b + sin_a * sin_b) - 1e-9);
}

OMNIDWA_SIMD_CLONES void UnknownCostBounds::add_clear_lower_bounds(const double* px, const double* py, const double* pz, std::size_t m,
                                               double weight, double* L) const {
  constexpr std::size_t kBlock = 128;
  alignas(64) double sum[kBlock];
  const double scale = weight * (1.0 - 1e-9);
  for (std::size_t b0 = 0; b0 < m; b0 += kBlock) {
    const std::size_t n = std::min(kBlock, m - b0);
    for (std::size_t j = 0; j < n; ++j) sum[j] = 0.0;
    for (std::size_t g = 0; g < count_; ++g) {
      const double cx = groups_[g].c.x(), cy = groups_[g].c.y(), cz = groups_[g].c.z();
      const double gm = groups_[g].m, s2a = groups_[g].s2_plus_a, in2 = groups_[g].inside2;
      for (std::size_t j = 0; j < n; ++j) {
        const double dx = px[b0 + j] - cx, dy = py[b0 + j] - cy, dz = pz[b0 + j] - cz;
        const double D2 = dx * dx + dy * dy + dz * dz;
        sum[j] += D2 < in2 ? gm / (D2 + s2a) : 0.0;
      }
    }
    for (std::size_t j = 0; j < n; ++j) L[b0 + j] += scale * sum[j];
  }
}

OMNIDWA_SIMD_CLONES void UnknownCostBounds::add_face_lower_bounds(const double* px, const double* py, const double* pz, const double* nx,
                                              const double* ny, const double* nz, std::size_t m, double weight,
                                              double* L) const {
  if (empty_) return;
  const double cx = ball_c_.x(), cy = ball_c_.y(), cz = ball_c_.z(), r = ball_r_, rin = ball_r_ * (1.0 + 1e-9);
  for (std::size_t j = 0; j < m; ++j) {
    // face_lower_bound, branch-free
    const double dx = cx - px[j], dy = cy - py[j], dz = cz - pz[j];
    const double D = std::sqrt(dx * dx + dy * dy + dz * dz);
    const bool inside = D <= rin;
    const double Ds = inside ? 1.0 : D;
    const double sin_b = r / Ds, cos_b = std::sqrt(std::max(0.0, (Ds - r) * (Ds + r))) / Ds;
    const double cos_a = std::clamp((nx[j] * dx + ny[j] * dy + nz[j] * dz) / Ds, -1.0, 1.0);
    const double cx_ = ny[j] * dz - nz[j] * dy, cy_ = nz[j] * dx - nx[j] * dz, cz_ = nx[j] * dy - ny[j] * dx;
    const double sin_a = std::min(1.0, std::sqrt(cx_ * cx_ + cy_ * cy_ + cz_ * cz_) / Ds);  // as face_lower_bound
    const double lb = std::max(0.0, 1.0 - (cos_a * cos_b + sin_a * sin_b) - 1e-9);
    L[j] += (inside || cos_a >= cos_b) ? 0.0 : weight * lb;
  }
}

double UnknownCostBounds::term_lower_bound(CostTermId id, const Vec3& p_S, const Quat& q_S,
                                           const Vec3& camera_axis_B) const {
  switch (id) {
    case CostTermId::Clear: return clear_lower_bound(p_S);
    case CostTermId::Face: return face_lower_bound(p_S, q_S * camera_axis_B);
    default: return 0.0;
  }
}

namespace {
// The fused kernels below know these terms' bounds; the table must agree.
constexpr bool bounds_match_table() {
  for (const auto& t : kCostTerms) {
    const bool end_pose = t.id == CostTermId::Goal || t.id == CostTermId::Head || t.id == CostTermId::Look;
    const bool unknown = t.id == CostTermId::Clear || t.id == CostTermId::Face;
    if ((t.bound == CostTermBound::EndPose) != end_pose || (t.bound == CostTermBound::UnknownSet) != unknown) return false;
  }
  return true;
}
static_assert(bounds_match_table(), "a new term with a bound needs its place in cost_lower_bounds and term_lower_bound");
}  // namespace

OMNIDWA_SIMD_CLONES void cost_lower_bounds(const LowerBoundContext& ctx, const EndPoses& e, std::size_t first, std::size_t last,
                       double* L) {
  constexpr std::size_t kGoal = cost_term_index(CostTermId::Goal), kHead = cost_term_index(CostTermId::Head),
                        kLook = cost_term_index(CostTermId::Look), kClear = cost_term_index(CostTermId::Clear),
                        kFace = cost_term_index(CostTermId::Face);
  const auto& w = ctx.w;
  const std::size_t m = last - first;
  const double* __restrict px = e.px.data() + first;
  const double* __restrict py = e.py.data() + first;
  const double* __restrict pz = e.pz.data() + first;
  const double* __restrict qw = e.qw.data() + first;
  const double* __restrict qx = e.qx.data() + first;
  const double* __restrict qy = e.qy.data() + first;
  const double* __restrict qz = e.qz.data() + first;
  double* __restrict out = L + first;
  const double gx = ctx.p_goal_W.x(), gy = ctx.p_goal_W.y(), gz = ctx.p_goal_W.z();
  const double hw = ctx.q_goal_W.w(), hx = ctx.q_goal_W.x(), hy = ctx.q_goal_W.y(), hz = ctx.q_goal_W.z();
  const double lx = ctx.p_look_W.x(), ly = ctx.p_look_W.y(), lz = ctx.p_look_W.z();
  const double ax = ctx.camera_axis_B.x(), ay = ctx.camera_axis_B.y(), az = ctx.camera_axis_B.z();
  const double wg = w[kGoal] * (1.0 - 1e-12), wh = w[kHead] * (1.0 - 1e-9), wl = w[kLook];
  constexpr std::size_t kBlock = 128;
  alignas(64) double nx[kBlock], ny[kBlock], nz[kBlock];
  const bool face = ctx.unknown && w[kFace] != 0.0;
  for (std::size_t b0 = 0; b0 < m; b0 += kBlock) {
    const std::size_t n = std::min(kBlock, m - b0);
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t i = b0 + j;
      double acc = 0.0;
      // eq. 3
      const double dgx = px[i] - gx, dgy = py[i] - gy, dgz = pz[i] - gz;
      acc += wg * std::sqrt(dgx * dgx + dgy * dgy + dgz * dgz);
      // eq. 5, bounded (cost_head_lower_bound)
      // u is summed in another order than cost_head's dot (|difference| < 1e-15 for unit
      // quaternions); raising it by 2e-15 keeps 1 - u below cost_head's.
      const double u = std::min(1.0, std::abs(qw[i] * hw + qx[i] * hx + qy[i] * hy + qz[i] * hz) + 2e-15);
      acc += wh * (2.0 * std::sqrt(2.0 * (1.0 - u)));
      // eq. 6: n_fwd = q a q^-1 (a + w t + v x t, t = 2 v x a), t_path = (p_look - p_S)/|.|
      const double tx = 2.0 * (qy[i] * az - qz[i] * ay), ty = 2.0 * (qz[i] * ax - qx[i] * az), tz = 2.0 * (qx[i] * ay - qy[i] * ax);
      const double fx = ax + qw[i] * tx + (qy[i] * tz - qz[i] * ty);
      const double fy = ay + qw[i] * ty + (qz[i] * tx - qx[i] * tz);
      const double fz = az + qw[i] * tz + (qx[i] * ty - qy[i] * tx);
      nx[j] = fx, ny[j] = fy, nz[j] = fz;
      const double dlx = lx - px[i], dly = ly - py[i], dlz = lz - pz[i];
      const double dn = std::sqrt(dlx * dlx + dly * dly + dlz * dlz);
      const double look = dn < 1e-9 ? 0.0 : 1.0 - (fx * dlx + fy * dly + fz * dlz) / (dn < 1e-9 ? 1.0 : dn);
      acc += wl * (look * (1.0 - 1e-12) - 1e-12);
      out[b0 + j] = acc;
    }
    if (ctx.unknown && w[kClear] != 0.0) ctx.unknown->add_clear_lower_bounds(px + b0, py + b0, pz + b0, n, w[kClear], out + b0);
    if (face) ctx.unknown->add_face_lower_bounds(px + b0, py + b0, pz + b0, nx, ny, nz, n, w[kFace], out + b0);
  }
}

}  // namespace omnidwa
