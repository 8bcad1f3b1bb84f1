#pragma once
// The vehicle file's one reader (file format: docs/vehicle.md; default vehicle:
// vehicles/omnicopter.yaml). It reads the planner's model (VehicleModel) and hands the
// simulator's sections (`simulation:`, `body:`) to a reader the simulator supplies
// (sim::load_vehicle_file), so one pass over the file checks every key.
#include <filesystem>
#include <functional>
#include <string_view>

#include "omnidwa/io/yaml_util.hpp"
#include "omnidwa/vehicle.hpp"

namespace omnidwa::io {

namespace yaml {
class Value;
}

//! Reads the sections beyond the planner's model; each pointer is null when the file has no
//! such section. Called after the model was read and validated.
using VehicleSectionsReader = std::function<void(const yaml::Value& root, const yaml::Value* simulation,
                                                 const yaml::Value* body)>;

//! Reads and validates a vehicle file. Throws ConfigError ("FILE:LINE: ...") on a file that
//! cannot be read, a YAML syntax error, an unknown key, a missing required key, a bad value,
//! or (listing every problem) a model that VehicleModel::validate() rejects.
//! Required: spheres, inflation_m, limits.velocity_max, limits.acceleration_max.
//! Optional, keeping VehicleModel's in-class default when absent: name ("vehicle"),
//! camera (identity mount at the body origin). Top-level `simulation:` and `body:` go to
//! `sections` (without one they are accepted unread: a planner-only user has no simulator).
VehicleModel load_vehicle(const std::filesystem::path& file, const VehicleSectionsReader& sections = {});

//! As load_vehicle, from text; `source_name` is the file name used in error messages.
VehicleModel parse_vehicle_yaml(std::string_view text, std::string_view source_name,
                                const VehicleSectionsReader& sections = {});

}  // namespace omnidwa::io
