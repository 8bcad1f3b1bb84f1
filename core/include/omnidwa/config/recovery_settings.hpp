#pragma once
// The description (config/setting.hpp) of the stall recovery's settings (issue 14,
// path_recovery.hpp; docs/global-planning.md).
#include "omnidwa/config/setting.hpp"
#include "omnidwa/path_recovery.hpp"

namespace omnidwa {

template <class V>
void describe(RecoveryParams& c, V& v) {
  using config::Range;
  v.flag("enabled", c.enabled,
         "beyond the paper: on a stall, plan a detour to the path beyond the blockage (off: a stall ends the flight)");
  v.choice("planner", c.planner,
           {{"rrtconnect", DetourSearch::RrtConnect}, {"bitstar", DetourSearch::BitStar}, {"rrtstar", DetourSearch::RrtStar},
            {"informed_rrtstar", DetourSearch::InformedRrtStar}},
           "the detour's search (rrtconnect: a feasible way fast; the others asymptotically optimal, slower)");
  v.number("trigger_time_s", c.trigger_time_s, Range::positive(), "s",
           "recover when progress grew less than trigger_progress_m within this (< supervisor.stall_time_s)");
  v.number("trigger_progress_m", c.trigger_progress_m, Range::non_negative(), "m", "... see trigger_time_s");
  v.integer("max_attempts", c.max_attempts, Range::at_least(1), "", "attempts (farther rejoin, wider search) before blocked");
  v.number("rejoin_ahead_m", c.rejoin_ahead_m, Range::positive(), "m", "attempt k rejoins the path (k+1) times this beyond the stall");
  v.number("search_margin_m", c.search_margin_m, Range::positive(), "m", "attempt k searches (k+1) times this around start and rejoin");
  v.number("same_place_m", c.same_place_m, Range::non_negative(), "m", "a stall this close to the last one starts at the next attempt");
  v.number("time_budget_s", c.time_budget_s, Range::positive(), "s", "wall-clock cap of one attempt's search");
  v.integer("iterations", c.iterations, Range::at_least(1), "", "planner iterations of one attempt (the deterministic stop)");
  v.number("min_observed_m", c.min_observed_m, Range::non_negative(), "m",
           "unknown obstacles on: the detour is flown as far as the camera saw it free, at least this far");
  v.number("unknown_margin_m", c.unknown_margin_m, Range::non_negative(), "m",
           "a detour keeps this much more than r_inf from O_u points (eq. 1 against the static map)");
  v.number("unknown_margin_ramp_per_m", c.unknown_margin_ramp_per_m, Range::in(1e-3, 100.0), "m/m",
           "the margin grows from what the stalled pose has at this rate per metre travelled (< 1: leave a corner sideways)");
  v.number("margin_hold_m", c.margin_hold_m, Range::in(0.0, 10.0), "m",
           "... after the stalled pose's margins held for this distance (wedged between two obstacles: slide out)");
  v.number("retreat_max_m", c.retreat_max_m, Range::in(0.0, 50.0), "m",
           "no detour from the stalled pose: back out along the flown poses up to this far, then search (0: off)");
}

}  // namespace omnidwa
