#pragma once
// The scenario options shared by `run`, `trials` and `sweep`: --set KEY=VALUE (repeatable),
// and the record of how a trials run was invoked (so `run --trial DIR/trial_007` can replay
// one trial exactly).
#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace omnidwa::cli {

//! Adds `--set KEY=VALUE` (repeatable; one KEY=VALUE per --set) to `sub`.
inline void add_set_option(CLI::App& sub, std::vector<std::string>& sets) {
  sub.add_option("--set", sets,
                 "Override a scenario setting, KEY=VALUE with KEY the dotted YAML path and VALUE a YAML scalar or flow "
                 "sequence (planner.sampler.samples=2000, name=x, world.unknown_boxes=[]); repeatable, checked like the file; "
                 "keys: `omnidwa config --schema`")
      ->take_all()
      ->expected(1)
      ->allow_extra_args(false);
  sub.add_option_function<std::string>(
      "--profile", [&sets](const std::string& name) { sets.push_back("profile=" + name); },
      "Apply a settings profile below the file's own settings (same as --set profile=NAME): faithful = the paper's "
      "mechanisms where round 2 added safety options; `omnidwa config --profiles`");
}

//! Where a trials run keeps its invocation: DIR/invocation.json.
inline std::filesystem::path invocation_file(const std::filesystem::path& trials_dir) { return trials_dir / "invocation.json"; }

}  // namespace omnidwa::cli
