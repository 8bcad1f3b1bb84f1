#pragma once
// YAML <-> VehicleModel (file format: docs/vehicle.md; default vehicle: vehicles/omnicopter.yaml).
#include <filesystem>
#include <string_view>

#include "omnidwa/io/yaml_util.hpp"
#include "omnidwa/vehicle.hpp"

namespace omnidwa::io {

//! Reads and validates a vehicle file. Throws ConfigError ("FILE:LINE: ...") on a file that
//! cannot be read, a YAML syntax error, an unknown key, a missing required key, a bad value,
//! or (listing every problem) a model that VehicleModel::validate() rejects.
//! Required: spheres, inflation_m, limits.velocity_max, limits.acceleration_max.
//! Optional, keeping VehicleModel's in-class default when absent: name ("vehicle"),
//! camera (identity mount at the body origin). Top-level `simulation:` and `body:` are
//! accepted and not read here (the simulator's loader reads them).
VehicleModel load_vehicle(const std::filesystem::path& file);

//! As load_vehicle, from text; `source_name` is the file name used in error messages.
VehicleModel parse_vehicle_yaml(std::string_view text, std::string_view source_name);

}  // namespace omnidwa::io
