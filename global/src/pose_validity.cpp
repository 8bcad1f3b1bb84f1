#include "omnidwa/global/pose_validity.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace omnidwa::global {
namespace {

std::string vec_text(const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f)", v.x(), v.y(), v.z());
  return buf;
}

CollisionOptions early_out() {
  CollisionOptions o;
  o.bounding_sphere_early_out = true;  // never changes an answer (collision.hpp)
  return o;
}

}  // namespace

std::string Contact::text() const {
  char r[32];
  std::snprintf(r, sizeof r, "%.3f", r_inf_m);
  return "sphere " + std::to_string(sphere) + " (centre " + vec_text(sphere_center_W) + ", r_inf " + r +
         " m) within r_inf of " + (unknown ? "unknown" : "static") + " obstacle point " + vec_text(obstacle_W);
}

PoseValidity::PoseValidity(const VehicleModel& vehicle, const DistanceQuery* static_map, const DistanceQuery* unknown,
                           double unknown_margin_m)
    : vehicle_(vehicle),
      checker_(vehicle, early_out()),
      static_map_(static_map),
      unknown_(unknown),
      unknown_margin_m_(unknown_margin_m),
      bound_(vehicle.bounding_sphere()) {
  if (!(unknown_margin_m >= 0.0)) throw std::invalid_argument("PoseValidity: unknown_margin_m must be >= 0");
  if (static_map_ == nullptr) throw std::invalid_argument("PoseValidity: the static map is required");
  for (const auto& s : vehicle_.spheres) max_center_norm_m_ = std::max(max_center_norm_m_, s.center_B.norm());
}

bool PoseValidity::valid(const Pose& T) const {
  const double ms = static_margin_at(T.p_W);
  if (ms == 0.0) {
    if (checker_.pose_collides(T, *static_map_)) return false;
  } else {
    for (std::size_t i = 0; i < vehicle_.spheres.size(); ++i)
      if (static_map_->any_closer_than(T.transform(vehicle_.spheres[i].center_B), vehicle_.inflated_radius(i) + ms)) return false;
  }
  if (unknown_ == nullptr) return true;
  if (unknown_margin_m_ == 0.0 && !ramp_) return !checker_.pose_collides(T, *unknown_);
  const double m = margin_at(T.p_W);
  if (!unknown_->any_closer_than(T.transform(bound_.center_B), bound_.radius_m + vehicle_.inflation_m + m)) return true;
  for (std::size_t i = 0; i < vehicle_.spheres.size(); ++i)
    if (unknown_->any_closer_than(T.transform(vehicle_.spheres[i].center_B), vehicle_.inflated_radius(i) + m)) return false;
  return true;
}

std::optional<Contact> PoseValidity::first_contact(const Pose& T) const {
  for (std::size_t i = 0; i < vehicle_.spheres.size(); ++i) {
    const Vec3 c = T.p_W + T.q_W_B * vehicle_.spheres[i].center_B;
    for (const DistanceQuery* m : {static_map_, unknown_}) {
      const double r = vehicle_.inflated_radius(i) + (m == unknown_ ? margin_at(T.p_W) : static_margin_at(T.p_W));
      if (m == nullptr || !m->any_closer_than(c, r)) continue;
      std::size_t idx = 0;
      m->nearest_squared(c, &idx);
      Contact k;
      k.sphere = static_cast<int>(i);
      k.sphere_center_W = c;
      k.r_inf_m = r;
      k.obstacle_W = m->points()[idx];
      k.unknown = m == unknown_;
      return k;
    }
  }
  return std::nullopt;
}

double PoseValidity::largest_margin(const VehicleModel& v, const DistanceQuery& m, const Pose& T, double cap) {
  double m0 = cap;
  for (std::size_t i = 0; i < v.spheres.size(); ++i) {
    const double d2 = m.nearest_squared(T.transform(v.spheres[i].center_B));
    m0 = std::min(m0, std::sqrt(d2) - v.inflated_radius(i));
  }
  return m0;
}

void PoseValidity::ramp_margin_from(const Pose& start, double rate_per_m, bool static_too, double hold_m) {
  if (!(rate_per_m > 0.0) || !std::isfinite(rate_per_m))
    throw std::invalid_argument("PoseValidity::ramp_margin_from: rate_per_m must be > 0");
  if (!(hold_m >= 0.0) || !std::isfinite(hold_m)) throw std::invalid_argument("PoseValidity::ramp_margin_from: hold_m must be >= 0");
  ramp_rate_ = rate_per_m;
  ramp_hold_m_ = hold_m;
  ramp_origin_W_ = start.p_W;
  // m0 < 0: the start is inside the inflation margin (the planner's margin recovery lets the
  // vehicle be there); the start still passes, down to the bare spheres.
  if (static_too) {
    ramp_static_ = true;
    ramp_s0_ = std::max(-vehicle_.inflation_m, largest_margin(vehicle_, *static_map_, start, 0.0) - 1e-9);
  }
  if (unknown_ == nullptr) return;
  ramp_ = true;
  ramp_m0_ = std::max(-vehicle_.inflation_m, largest_margin(vehicle_, *unknown_, start, unknown_margin_m_) - 1e-9);
}

double PoseValidity::max_sphere_displacement_m(const Pose& a, const Pose& b) const {
  return (b.p_W - a.p_W).norm() + a.q_W_B.angularDistance(b.q_W_B) * max_center_norm_m_;
}

bool PoseValidity::motion_valid(const Pose& a, const Pose& b, double res_m, int* checks) const {
  const int n = std::max(1, static_cast<int>(std::ceil(max_sphere_displacement_m(a, b) / res_m - 1e-12)));
  for (int i = 1; i <= n; ++i) {
    if (checks) ++*checks;
    if (!valid(interpolate(a, b, static_cast<double>(i) / n))) return false;
  }
  return true;
}

Pose interpolate(const Pose& a, const Pose& b, double f) {
  return {a.p_W + f * (b.p_W - a.p_W), a.q_W_B.slerp(f, b.q_W_B).normalized()};
}

}  // namespace omnidwa::global
