#include "omnidwa/blockage.hpp"

#include <cstdio>

namespace omnidwa {

const char* to_string(BlockedBy b) {
  switch (b) {
    case BlockedBy::None: return "none";
    case BlockedBy::StaticMap: return "static_map";
    case BlockedBy::UnknownObstacles: return "unknown_obstacles";
    case BlockedBy::TiltEnvelope: return "tilt_envelope";
    case BlockedBy::UnobservedSpace: return "unobserved_space";
  }
  return "?";
}

void BlockageWindow::add(const PlanCounts& c, double progress_m) {
  ++sums_.cycles;
  sums_.sampled += c.sampled;
  sums_.feasible += c.feasible;
  sums_.rejected_static += c.rejected_static;
  sums_.rejected_unknown += c.rejected_unknown;
  sums_.rejected_tilt += c.rejected_tilt;
  sums_.rejected_unobserved += c.rejected_unobserved;
  sums_.arc_length_m = progress_m;
}

Blockage BlockageWindow::report(const Vec3& p_W) const {
  Blockage b = sums_;
  b.p_W = p_W;
  std::size_t best = 0;
  const std::pair<BlockedBy, std::size_t> order[] = {{BlockedBy::StaticMap, b.rejected_static},
                                                     {BlockedBy::UnknownObstacles, b.rejected_unknown},
                                                     {BlockedBy::TiltEnvelope, b.rejected_tilt},
                                                     {BlockedBy::UnobservedSpace, b.rejected_unobserved}};
  for (const auto& [by, n] : order)
    if (n > best) best = n, b.blocked_by = by;
  return b;
}

std::string Blockage::text() const {
  const std::size_t rejected = rejected_static + rejected_unknown + rejected_tilt + rejected_unobserved;
  const char* what = blocked_by == BlockedBy::StaticMap          ? "the static map"
                     : blocked_by == BlockedBy::UnknownObstacles ? "unknown obstacles (O_u)"
                     : blocked_by == BlockedBy::TiltEnvelope     ? "the tilt envelope"
                     : blocked_by == BlockedBy::UnobservedSpace  ? "unobserved space (braking rule)"
                                                                 : "nothing (every move free, none progressing: a local minimum)";
  std::size_t n = 0;
  switch (blocked_by) {
    case BlockedBy::StaticMap: n = rejected_static; break;
    case BlockedBy::UnknownObstacles: n = rejected_unknown; break;
    case BlockedBy::TiltEnvelope: n = rejected_tilt; break;
    case BlockedBy::UnobservedSpace: n = rejected_unobserved; break;
    case BlockedBy::None: break;
  }
  char buf[320];
  const double per_cycle = cycles ? static_cast<double>(feasible) / static_cast<double>(cycles) : 0.0;
  if (blocked_by == BlockedBy::None)
    std::snprintf(buf, sizeof buf, "%s; %.0f feasible samples per cycle over %zu cycles; at (%.2f, %.2f, %.2f), s = %.2f m", what,
                  per_cycle, cycles, p_W.x(), p_W.y(), p_W.z(), arc_length_m);
  else
    std::snprintf(buf, sizeof buf, "%s (%zu of %zu rejected samples; %.0f feasible per cycle over %zu cycles); at (%.2f, %.2f, %.2f), s = %.2f m",
                  what, n, rejected, per_cycle, cycles, p_W.x(), p_W.y(), p_W.z(), arc_length_m);
  return buf;
}

}  // namespace omnidwa
