#include "omnidwa/cost_bounds.hpp"

#include <algorithm>
#include <cmath>

namespace omnidwa {

double cost_head_lower_bound(const Quat& q_S, const Quat& q_goal) {
  const double u = std::clamp(std::abs(q_S.dot(q_goal)), 0.0, 1.0);  // as cost_head (eq. 5)
  return 2.0 * std::sqrt(2.0 * (1.0 - u)) * (1.0 - 1e-9);
}

void UnknownCostBounds::build(const std::vector<Vec3>& points, double field_radius_m,
                              double clearance_min_distance_m) {
  count_ = 0;
  empty_ = points.empty();
  if (empty_) return;
  const double a = clearance_min_distance_m * clearance_min_distance_m;
  order_.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) order_[i] = i;
  // Median splits of the widest axis, breadth first, until kMaxGroups ranges (or single points).
  std::pair<std::size_t, std::size_t> ranges[kMaxGroups];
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
    if (D2 < G.inside2) sum += G.m / (D2 + G.s2_plus_a);
  }
  return sum * (1.0 - 1e-9);
}

double UnknownCostBounds::face_lower_bound(const Vec3& p_S, const Vec3& n_fwd) const {
  if (empty_) return 0.0;
  const Vec3 d = ball_c_ - p_S;
  const double D = d.norm();
  if (D <= ball_r_ * (1.0 + 1e-9)) return 0.0;
  const double sin_b = ball_r_ / D, cos_b = std::sqrt(std::max(0.0, 1.0 - sin_b * sin_b));
  const double cos_a = std::clamp(n_fwd.dot(d) / D, -1.0, 1.0), sin_a = std::sqrt(std::max(0.0, 1.0 - cos_a * cos_a));
  if (cos_a >= cos_b) return 0.0;  // alpha <= beta: n_fwd may point at a point of the ball
  // cos(alpha - beta) = cos a cos b + sin a sin b
  return std::max(0.0, 1.0 - (cos_a * cos_b + sin_a * sin_b) - 1e-9);
}

}  // namespace omnidwa
