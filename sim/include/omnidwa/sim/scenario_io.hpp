#pragma once
// Scenario files (YAML, strict): an unknown key is an error naming the key, the file and the
// line; a bad value names the field, the value and the allowed range. Relative paths resolve
// against the scenario file's folder. The keys and their ranges come from the descriptions in
// scenario_settings.hpp; the reference table is docs/scenarios.md (`omnidwa config --schema`).
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "omnidwa/sim/scenario.hpp"

namespace omnidwa::sim {

//! Loads and validates a scenario file (and the vehicle file and path file it names); a
//! `path: {plan: ...}` is planned here (plan_scenario_path, scenario_path.hpp).
//! `overrides` are "KEY=VALUE" texts (`--set`): KEY the dotted YAML path
//! ("planner.sampler.samples"), VALUE a YAML scalar or flow collection; each replaces or adds
//! that key before the file is read, with the same checks (errors name "--set KEY=VALUE").
//! Throws io::ConfigError naming the file and line (or the override).
ScenarioSpec load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

//! The same from text; relative paths resolve against base_dir. A pure conversion: a
//! `path: {plan: ...}` is left in path_plan (path empty) for plan_scenario_path.
ScenarioSpec parse_scenario_yaml(std::string_view text, std::string_view source_name,
                                 const std::filesystem::path& base_dir, const std::vector<std::string>& overrides = {});

//! The vehicle file's one reader: the planner's model (returned; io::load_vehicle) and, from
//! the same parse, the `simulation:` (dynamics) and `body:` (true geometry) sections into
//! `dynamics` and `body`; missing sections keep the omnicopter defaults (the body's rotor discs
//! then follow the dynamics' rotor thrust directions).
VehicleModel load_vehicle_file(const std::filesystem::path& vehicle_file, VehicleSimParams& dynamics, BodyGeometry& body);

//! load_vehicle_file without the planner's model.
void load_vehicle_simulation(const std::filesystem::path& vehicle_file, VehicleSimParams& dynamics,
                             BodyGeometry& body);

//! Waypoints from a file: .csv (x,y,z,qw,qx,qy,qz per line; '#' comments) or .yaml
//! (`waypoints: [{position: [...], orientation: [...]}, ...]`).
GlobalPath load_path_file(const std::filesystem::path& file);

}  // namespace omnidwa::sim
