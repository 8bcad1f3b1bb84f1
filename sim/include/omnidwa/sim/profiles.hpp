#pragma once
// Scenario profiles: a named set of settings applied BELOW a scenario file's own (and below
// --set): `profile: NAME` in the file, or `--profile NAME` on the command line. A key the file
// (or --set) gives keeps its value; the profile fills in the others.
//
//   faithful  the paper's mechanisms wherever round 2 added a safety option (issue 13): O_u
//             forgets by TTL, no tilt envelope, no braking rule, no margin recovery, the dynamic
//             window's braking, no threat memory, the paper's facing rule, braking checked at once
//             after an evasion. This is the configuration scripts/paper.sh's reproduction was
//             measured with (docs/experiments.md); the shipped defaults are safer.
//   paper     faithful plus the settings the paper does not state that reproduce its figures
//             best (issue 20's calibration study, scripts/calibrate.sh; docs/experiments.md
//             "Calibration"): for reproduction only, not for flying.
#include <string>
#include <string_view>
#include <vector>

namespace omnidwa::sim {

struct ScenarioProfile {
  std::string_view name;
  std::string_view description;
  std::vector<std::string_view> settings;  //!< KEY=VALUE, KEY the dotted scenario path
};

//! Every profile, in documentation order.
const std::vector<ScenarioProfile>& scenario_profiles();
//! The profile called `name`, or nullptr.
const ScenarioProfile* find_profile(std::string_view name);
//! "faithful, ..." (for error messages).
std::string profile_names();

}  // namespace omnidwa::sim
