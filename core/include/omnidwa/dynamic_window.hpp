#pragma once
// The dynamic window (paper section II-A): per axis, the body-twist commands reachable
// from the current twist within one planning period dt under the acceleration limits,
// intersected with the velocity limits:
//   [max(-v_max, v - a_max dt), min(v_max, v + a_max dt)].
// Out-of-limits rule: if the current twist lies so far outside the limits on an axis that
// this interval is empty (|v| > v_max + a_max dt, e.g. after a disturbance), the window on
// that axis collapses to the nearest limit (+v_max or -v_max): every command stays within
// the velocity limits and decelerates back toward them. When |v| exceeds v_max by less
// than a_max dt the formula itself already yields a non-empty window inside the limits.
#include <array>

#include "omnidwa/geometry.hpp"
#include "omnidwa/vehicle.hpp"

namespace omnidwa {

struct DynamicWindow {
  std::array<double, 6> lo{}, hi{};  //!< axis order vx, vy, vz, wx, wy, wz

  bool contains(const Twist& t) const;
  //! Per-axis clip into [lo, hi].
  Twist clip(const Twist& t) const;
  //! The command in the window closest to zero twist (the braking command).
  Twist closest_to_zero() const;
  double width(int axis) const { return hi[axis] - lo[axis]; }
};

//! Window for current body twist `current` after period dt_s [s]. Requires valid limits
//! and a finite twist (the planner checks both before calling).
DynamicWindow compute_dynamic_window(const Twist& current, const Limits& limits, double dt_s);

}  // namespace omnidwa
