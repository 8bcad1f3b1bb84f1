#pragma once
// Where the CLI finds the files it ships with (the default scenario).
#include <filesystem>

namespace omnidwa::cli {

//! scenarios/default.yaml: $OMNIDWA_SCENARIO_DIR/default.yaml, else the installed share
//! folder next to the executable, else the source tree the binary was built from.
std::filesystem::path default_scenario_path();

}  // namespace omnidwa::cli
