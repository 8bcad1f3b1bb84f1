// PlannerConfig::validate_safety(): the fields of the safety constraints (issue 13). In its own
// file so PlannerConfig::validate() only gains the one call.
#include <cmath>

#include "omnidwa/geometry.hpp"
#include "omnidwa/planner_config.hpp"
#include "omnidwa/validation.hpp"

namespace omnidwa {

std::vector<std::string> PlannerConfig::validate_safety() const {
  std::vector<std::string> p;
  auto tilt = [&](const char* n, double v) {
    if (!std::isfinite(v) || v < 0.0 || v > kPi)
      p.push_back(std::string("planner.") + n + " must be 0 (unlimited) or in (0, pi] rad, got " + format_number(v));
  };
  tilt("tilt_max_standard_rad", tilt_max_standard_rad);
  tilt("tilt_max_agile_rad", tilt_max_agile_rad);
  if (!std::isfinite(braking_latency_s) || braking_latency_s < 0.0)
    p.push_back("planner.braking_latency_s must be finite and >= 0, got " + format_number(braking_latency_s));
  return p;
}

}  // namespace omnidwa
