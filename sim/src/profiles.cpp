#include "omnidwa/sim/profiles.hpp"

namespace omnidwa::sim {

namespace {

// The paper's mechanisms wherever round 2 added a safety option.
const std::vector<std::string_view>& faithful_settings() {
  static const std::vector<std::string_view> s = {
      "perception.unknown.memory=ttl",      // paper II-C: a voxel lives ttl_s
      "planner.tilt_max_standard_deg=0",    // no tilt envelope
      "planner.tilt_max_agile_deg=0",
      "planner.braking_rule=false",         // no safe-flight rule
      "planner.margin_recovery=false",      // eq. 1 with the full inflation, always
      "planner.emergency_brake=window",     // the dynamic window's braking
      "supervisor.threat_memory=false",     // a threat lives as long as its messages
      "facing.rule=paper",                  // eqs. 7-9 over all of O_u
      "evasion.partial_fallback=false",     // all candidates blocked: brake
      "evasion.choice=first",               // e_opt first, then the rotations in order
      "evasion.through_cpa=false",          // the manoeuvre's fixed duration
      "evasion.safety_margin_m=0",          // eq. 10: r_bounding + r_obstacle, no margin
      "recovery.enabled=false",             // a stall ends the flight (issue 14's recovery off)
      "robustness.latency_compensation=false",  // issue 15: plan from the odometry as it comes
      "robustness.odometry_loss=continue",      // issue 15: no odometry watchdog
      "perception.unknown.confirm_frames=1",    // issue 15: one frame puts a voxel in O_u
      "robustness.disturbance.compensation=false",  // issue 15: the command is sent as planned
      "faults.rotor.planner_reference=false",       // issue 15: the planner is not told of a lost rotor
      "map.from_triangles=false",               // II-B: densify the meshes, then voxelise
  };
  return s;
}

// faithful + the settings the paper does not state that reproduce its figures best (issue 20,
// scripts/calibrate.sh, docs/experiments.md "Calibration").
std::vector<std::string_view> paper_settings() {
  std::vector<std::string_view> s = faithful_settings();
  s.push_back("perception.unknown.voxel_size_m=0.25");  // O_u at 0.25 m: eq. 7 sums over fewer points
  return s;
}

}  // namespace

const std::vector<ScenarioProfile>& scenario_profiles() {
  static const std::vector<ScenarioProfile> profiles = {
      {"faithful",
       "the paper's mechanisms wherever issue 13 added a safety option (the configuration of scripts/paper.sh's "
       "reproduction)",
       faithful_settings()},
      {"paper",
       "faithful plus the unstated settings that reproduce the paper's E6 figures best: O_u voxels of 0.25 m "
       "(issue 20's calibration study, docs/experiments.md)",
       paper_settings()},
  };
  return profiles;
}

const ScenarioProfile* find_profile(std::string_view name) {
  for (const auto& p : scenario_profiles())
    if (p.name == name) return &p;
  return nullptr;
}

std::string profile_names() {
  std::string s;
  for (const auto& p : scenario_profiles()) s += (s.empty() ? "" : ", ") + std::string(p.name);
  return s;
}

}  // namespace omnidwa::sim
