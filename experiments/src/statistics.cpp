#include "omnidwa/experiments/statistics.hpp"
#include "omnidwa/validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace omnidwa::experiments {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

Interval wilson_interval(int successes, int n, double z) {
  if (n < 0 || successes < 0 || successes > n)
    throw std::invalid_argument("wilson_interval: need 0 <= successes <= n, got successes " + std::to_string(successes) +
                                ", n " + std::to_string(n));
  if (n == 0) return {0.0, 1.0};
  const double nn = n, p = successes / nn, z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)) / denom;
  // Exact ends at 0 and n (the formula gives them up to rounding).
  const double lo = successes == 0 ? 0.0 : std::max(0.0, centre - half);
  const double hi = successes == n ? 1.0 : std::min(1.0, centre + half);
  return {lo, hi};
}

double mean(std::span<const double> x) {
  if (x.empty()) return kNaN;
  double s = 0.0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double percentile(std::span<const double> x, double q) {
  if (!(q >= 0.0 && q <= 100.0)) throw std::invalid_argument("percentile: q must be in [0, 100], got " + format_number(q));
  if (x.empty()) return kNaN;
  std::vector<double> s(x.begin(), x.end());
  std::sort(s.begin(), s.end());
  const double h = (static_cast<double>(s.size()) - 1.0) * q / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= s.size()) return s.back();
  const double frac = h - static_cast<double>(lo);
  return s[lo] + frac * (s[lo + 1] - s[lo]);
}

double median(std::span<const double> x) { return percentile(x, 50.0); }

MetricStats summarize(std::span<const double> x) {
  const double mx = x.empty() ? std::numeric_limits<double>::quiet_NaN() : *std::max_element(x.begin(), x.end());
  return {mean(x), median(x), percentile(x, 95.0), mx};
}

double LineFit::crossing(double y) const {
  if (a == 0.0) return b == y ? 0.0 : std::numeric_limits<double>::infinity();
  return (y - b) / a;
}

LineFit fit_line(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size())
    throw std::invalid_argument("fit_line: x has " + std::to_string(x.size()) + " values, y has " + std::to_string(y.size()));
  if (x.size() < 2) throw std::invalid_argument("fit_line: need at least 2 points, got " + std::to_string(x.size()));
  // Centred sums (numerically better than the raw normal equations).
  const double mx = mean(x), my = mean(y);
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double dx = x[i] - mx, dy = y[i] - my;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  if (sxx == 0.0) throw std::invalid_argument("fit_line: every x is " + format_number(mx) + " (vertical line)");
  LineFit f;
  f.n = static_cast<int>(x.size());
  f.a = sxy / sxx;
  f.b = my - f.a * mx;
  double ss_res = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = y[i] - (f.a * x[i] + f.b);
    ss_res += r * r;
  }
  f.r2 = syy > 0.0 ? 1.0 - ss_res / syy : 1.0;
  return f;
}

GradingWeights GradingWeights::by_name(const std::string& name) {
  if (name == "baseline") return baseline();
  if (name == "facing" || name == "facing-focused") return facing_focused();
  throw std::invalid_argument("grading: unknown grading '" + name + "' (valid: baseline, facing)");
}

std::vector<std::string> GradingWeights::validate() const {
  std::vector<std::string> p;
  auto weight = [&](const char* n, double v) {
    if (!std::isfinite(v) || v < 0.0) p.push_back(std::string("grading.") + n + " must be finite and >= 0, got " + format_number(v));
  };
  auto scale = [&](const char* n, double v) {
    if (!std::isfinite(v) || v <= 0.0) p.push_back(std::string("grading.") + n + " must be finite and > 0, got " + format_number(v));
  };
  weight("cross_track", cross_track);
  weight("heading", heading);
  weight("distance", distance);
  weight("lookahead", lookahead);
  weight("collision_penalty", collision_penalty);
  scale("cross_track_ref_m", cross_track_ref_m);
  scale("heading_ref_deg", heading_ref_deg);
  scale("lookahead_ref_deg", lookahead_ref_deg);
  return p;
}

double grade_trial(const GradedTrial& t, const GradingWeights& w) {
  const double progress = std::clamp(t.progress_ratio, 0.0, 1.0);
  double g = w.cross_track * t.cross_track_mean_m / w.cross_track_ref_m;
  g += w.heading * t.heading_error_mean_deg / w.heading_ref_deg;
  g += w.distance * (1.0 - progress);
  g += w.lookahead * t.lookahead_error_mean_deg / w.lookahead_ref_deg;
  if (t.outcome == sim::Outcome::Collision) g += w.collision_penalty;
  return g;
}

}  // namespace omnidwa::experiments
