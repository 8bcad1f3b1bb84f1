#pragma once
// The global planner's validity test: exactly eq. 1 (collision.hpp) of the vehicle's inflated
// sphere model against the static map and, optionally, a second set (O_u), at single poses and
// along straight motions (position linear, orientation slerped) checked at a resolution that
// bounds how far any sphere centre moves between two checked poses.
//
// Motion resolution: with every sphere centre moving at most res between checked poses, a
// point between them is within res/2 of a checked centre, so each sphere's UN-inflated ball
// (radius r_inf - inflation) is clear along the whole motion when res <= inflation_m (the
// checked inflated balls are clear by eq. 1). Hence the default resolution is inflation_m.
#include <optional>
#include <string>

#include "omnidwa/collision.hpp"
#include "omnidwa/obstacle_map.hpp"
#include "omnidwa/vehicle.hpp"

namespace omnidwa::global {

//! The first sphere (in model order) that violates eq. 1 at a pose, and the obstacle point
//! nearest to its centre.
struct Contact {
  int sphere = -1;
  Vec3 sphere_center_W = Vec3::Zero();
  double r_inf_m = 0.0;
  Vec3 obstacle_W = Vec3::Zero();
  bool unknown = false;  //!< the point is in the second set (O_u), not the static map
  //! "sphere 3 (centre (x, y, z), r_inf R m) within r_inf of static obstacle point (x, y, z)"
  std::string text() const;
};

class PoseValidity {
 public:
  //! Maps not owned (must outlive this); static_map required, unknown may be null.
  //! unknown_margin_m >= 0 is added to every r_inf against `unknown` only (0: eq. 1 exactly).
  PoseValidity(const VehicleModel& vehicle, const DistanceQuery* static_map, const DistanceQuery* unknown = nullptr,
               double unknown_margin_m = 0.0);

  //! eq. 1 against both sets (the CollisionChecker's predicate, bounding-sphere early-out on;
  //! against `unknown` with r_inf + unknown_margin_m).
  //! Thread-safe, no allocation.
  bool valid(const Pose& T_W_B) const;
  //! The contact that makes T_W_B invalid, or none when valid.
  std::optional<Contact> first_contact(const Pose& T_W_B) const;
  //! From now on the margin against `unknown` at a pose is min(margin, m0 + rate |p - start|),
  //! m0 the largest margin the start pose itself has (down to -inflation_m: a start inside the
  //! inflation margin of O_u, where margin recovery may have left the vehicle, or wedged between
  //! obstacles), so a start nearer than the margin can leave: rate < 1 lets it leave in a
  //! direction that gains clearance slower than it moves (sideways out of a corner). Also with
  //! margin 0 (then only the inflation is ramped); no-op for O_u without an unknown set.
  //! static_too: the same for the static map with margin 0 (its inflation ramped in from what
  //! the start has, >= -inflation_m): a stalled vehicle inside the static inflation (the DWA's
  //! margin recovery) can leave; eq. 1 exactly everywhere farther. rate > 0.
  //! hold_m >= 0: the start's margins hold unchanged within this distance of it, and the ramp
  //! starts there (a vehicle wedged between two obstacles whose clearance grows in no direction
  //! at first, only when it slides along them, can leave).
  void ramp_margin_from(const Pose& start, double rate_per_m = 1.0, bool static_too = false, double hold_m = 0.0);
  //! An upper bound of how far any sphere centre moves from a to b: |dp| + angle(qa, qb) max|c_i|.
  double max_sphere_displacement_m(const Pose& a, const Pose& b) const;
  //! Every pose of the straight motion a -> b at a resolution res_m (see the file comment),
  //! b included, a not (it is assumed checked). The number of poses checked into *checks.
  bool motion_valid(const Pose& a, const Pose& b, double res_m, int* checks = nullptr) const;
  const VehicleModel& vehicle() const { return vehicle_; }

 private:
  VehicleModel vehicle_;
  CollisionChecker checker_;
  const DistanceQuery* static_map_;
  const DistanceQuery* unknown_;
  double max_center_norm_m_ = 0.0;
  double unknown_margin_m_ = 0.0;
  bool ramp_ = false;
  Vec3 ramp_origin_W_ = Vec3::Zero();
  double ramp_m0_ = 0.0;
  double ramp_rate_ = 1.0;
  double ramp_hold_m_ = 0.0;
  bool ramp_static_ = false;
  double ramp_s0_ = 0.0;  // <= 0
  double margin_at(const Vec3& p_W) const {
    return ramp_ ? std::min(unknown_margin_m_, ramp_m0_ + ramp_rate_ * ramp_distance(p_W)) : unknown_margin_m_;
  }
  double static_margin_at(const Vec3& p_W) const {
    return ramp_static_ ? std::min(0.0, ramp_s0_ + ramp_rate_ * ramp_distance(p_W)) : 0.0;
  }
  double ramp_distance(const Vec3& p_W) const { return std::max(0.0, (p_W - ramp_origin_W_).norm() - ramp_hold_m_); }
  static double largest_margin(const VehicleModel& v, const DistanceQuery& m, const Pose& T, double cap);
  Sphere bound_;  // the vehicle's bounding sphere (un-inflated)
};

//! Pose at fraction f in [0, 1] of the straight motion a -> b (lerp, slerp).
Pose interpolate(const Pose& a, const Pose& b, double f);

}  // namespace omnidwa::global
