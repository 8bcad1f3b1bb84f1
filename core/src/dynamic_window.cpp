#include "omnidwa/dynamic_window.hpp"

#include <algorithm>

namespace omnidwa {

DynamicWindow compute_dynamic_window(const Twist& current, const Limits& limits, double dt_s) {
  DynamicWindow w;
  const auto v = current.to_array();
  for (int a = 0; a < 6; ++a) {
    const double vmax = limits.velocity_max[a];
    const double dv = limits.acceleration_max[a] * dt_s;
    double lo = std::max(-vmax, v[a] - dv);
    double hi = std::min(vmax, v[a] + dv);
    if (lo > hi) {  // current twist beyond the reachable band of the limits: see header
      lo = hi = (v[a] > 0.0) ? vmax : -vmax;
    }
    w.lo[a] = lo;
    w.hi[a] = hi;
  }
  return w;
}

bool DynamicWindow::contains(const Twist& t) const {
  const auto a = t.to_array();
  for (int i = 0; i < 6; ++i)
    if (!(a[i] >= lo[i] && a[i] <= hi[i])) return false;
  return true;
}

Twist DynamicWindow::clip(const Twist& t) const {
  auto a = t.to_array();
  for (int i = 0; i < 6; ++i) a[i] = std::clamp(a[i], lo[i], hi[i]);
  return Twist::from_array(a);
}

Twist DynamicWindow::closest_to_zero() const { return clip(Twist{}); }

}  // namespace omnidwa
