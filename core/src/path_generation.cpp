#include "omnidwa/path_generation.hpp"

#include "omnidwa/validation.hpp"

#include <cmath>
#include <stdexcept>

namespace omnidwa {
namespace {

// Centripetal Catmull-Rom point on the span p1 -> p2 at u in [0, 1].
Vec3 catmull_rom(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3, double u) {
  auto knot = [](double t, const Vec3& a, const Vec3& b) { return t + std::sqrt(std::max((b - a).norm(), 1e-12)); };
  const double t0 = 0, t1 = knot(t0, p0, p1), t2 = knot(t1, p1, p2), t3 = knot(t2, p2, p3);
  const double t = t1 + u * (t2 - t1);
  const Vec3 a1 = (t1 - t) / (t1 - t0) * p0 + (t - t0) / (t1 - t0) * p1;
  const Vec3 a2 = (t2 - t) / (t2 - t1) * p1 + (t - t1) / (t2 - t1) * p2;
  const Vec3 a3 = (t3 - t) / (t3 - t2) * p2 + (t - t2) / (t3 - t2) * p3;
  const Vec3 b1 = (t2 - t) / (t2 - t0) * a1 + (t - t0) / (t2 - t0) * a2;
  const Vec3 b2 = (t3 - t) / (t3 - t1) * a2 + (t - t1) / (t3 - t1) * a3;
  return (t2 - t) / (t2 - t1) * b1 + (t - t1) / (t2 - t1) * b2;
}

}  // namespace

GlobalPath make_spline_path(const std::vector<Vec3>& cp, const PathGenerationParams& params) {
  if (cp.size() < 2) throw std::invalid_argument("path generation: need at least 2 control points, got " + std::to_string(cp.size()));
  if (!(params.step_m > 0.0) || !std::isfinite(params.step_m))
    throw std::invalid_argument("path generation: step_m must be finite and > 0");
  if (!params.roll_rad.empty() && params.roll_rad.size() != cp.size())
    throw std::invalid_argument("path generation: roll profile has " + std::to_string(params.roll_rad.size()) +
                                " values for " + std::to_string(cp.size()) + " control points");
  // Found by fuzz_scenario_yaml (round 2 session 5): a finite but huge coordinate (7.8e33)
  // overflowed the spline's arc length to NaN, and the waypoint count's cast was undefined.
  constexpr double kMaxCoordinate_m = 1e6;
  constexpr double kMaxWaypoints = 1e7;
  for (std::size_t i = 0; i < cp.size(); ++i) {
    if (!cp[i].allFinite()) throw std::invalid_argument("path generation: control point " + std::to_string(i) + " is not finite");
    if (cp[i].cwiseAbs().maxCoeff() > kMaxCoordinate_m)
      throw std::invalid_argument("path generation: control point " + std::to_string(i) + " has a coordinate beyond 1e6 m (" +
                                  format_number(cp[i].cwiseAbs().maxCoeff()) + ")");
  }
  for (std::size_t i = 1; i < cp.size(); ++i)
    if ((cp[i] - cp[i - 1]).norm() < 1e-9)
      throw std::invalid_argument("path generation: control points " + std::to_string(i - 1) + " and " + std::to_string(i) + " coincide");

  // Dense polyline of the spline (200 points per span), with the control-point parameter.
  std::vector<Vec3> dense;
  std::vector<double> param;  // span index + u
  const std::size_t spans = cp.size() - 1;
  for (std::size_t s = 0; s < spans; ++s) {
    const Vec3 p0 = s == 0 ? 2 * cp[0] - cp[1] : cp[s - 1];
    const Vec3 p3 = s + 2 < cp.size() ? cp[s + 2] : 2 * cp[s + 1] - cp[s];
    const int m = 200;
    for (int j = 0; j < m; ++j) {
      const double u = static_cast<double>(j) / m;
      dense.push_back(catmull_rom(p0, cp[s], cp[s + 1], p3, u));
      param.push_back(s + u);
    }
  }
  dense.push_back(cp.back());
  param.push_back(static_cast<double>(spans));

  std::vector<double> arc(dense.size(), 0.0);
  for (std::size_t i = 1; i < dense.size(); ++i) arc[i] = arc[i - 1] + (dense[i] - dense[i - 1]).norm();
  const double total = arc.back();
  if (!(total / params.step_m <= kMaxWaypoints))
    throw std::invalid_argument("path generation: the spline is " + format_number(total) + " m long, more than 1e7 waypoints of step_m " +
                                format_number(params.step_m) + " m");
  const int n = std::max(1, static_cast<int>(std::ceil(total / params.step_m - 1e-9)));

  std::vector<Waypoint> w;
  std::size_t j = 0;
  for (int i = 0; i <= n; ++i) {
    const double s = std::min(total, i * total / n);
    while (j + 1 < dense.size() - 1 && arc[j + 1] < s) ++j;
    const double seg = arc[j + 1] - arc[j];
    const double u = seg > 0 ? std::clamp((s - arc[j]) / seg, 0.0, 1.0) : 0.0;
    const Vec3 p = dense[j] + u * (dense[j + 1] - dense[j]);
    const double t = param[j] + u * (param[j + 1] - param[j]);
    const Vec3 tangent = (dense[j + 1] - dense[j]);
    Quat q = params.fixed_orientation;
    if (params.orientation == PathOrientation::TangentYaw)
      q = Quat(Eigen::AngleAxisd(std::atan2(tangent.y(), tangent.x()), Vec3::UnitZ()));
    if (!params.roll_rad.empty()) {
      const std::size_t k = std::min(static_cast<std::size_t>(t), spans - 1);
      const double f = t - k;
      const double roll = (1 - f) * params.roll_rad[k] + f * params.roll_rad[k + 1];
      q = q * Quat(Eigen::AngleAxisd(roll, Vec3::UnitX()));
    }
    w.push_back({i == n ? cp.back() : p, q.normalized()});
  }
  return GlobalPath(std::move(w));
}

}  // namespace omnidwa
