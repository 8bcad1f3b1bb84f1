#pragma once
// Scenario files (YAML, strict): an unknown key is an error naming the key, the file and the
// line; a bad value names the field and the value. Relative paths resolve against the
// scenario file's folder. The format is documented in docs/scenarios.md.
#include <filesystem>
#include <string_view>

#include "omnidwa/sim/scenario.hpp"

namespace omnidwa::sim {

//! Loads and validates a scenario file (and the vehicle file and path file it names).
//! Throws io::ConfigError naming the file and line.
ScenarioSpec load_scenario(const std::filesystem::path& file);

//! The same from text; relative paths resolve against base_dir.
ScenarioSpec parse_scenario_yaml(std::string_view text, std::string_view source_name,
                                 const std::filesystem::path& base_dir);

//! Reads the vehicle file's `simulation:` (dynamics) and `body:` (true geometry) sections
//! into `dynamics` and `body`; missing sections keep the omnicopter defaults (the body's
//! rotor discs then follow the dynamics' rotor thrust directions).
void load_vehicle_simulation(const std::filesystem::path& vehicle_file, VehicleSimParams& dynamics,
                             BodyGeometry& body);

//! Waypoints from a file: .csv (x,y,z,qw,qx,qy,qz per line; '#' comments) or .yaml
//! (`waypoints: [{position: [...], orientation: [...]}, ...]`).
GlobalPath load_path_file(const std::filesystem::path& file);

}  // namespace omnidwa::sim
