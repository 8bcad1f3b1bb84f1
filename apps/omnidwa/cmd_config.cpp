// `omnidwa config --schema [--json]`: the reference table of every scenario setting (key, type,
// default, unit, allowed values, meaning), generated from the descriptions the YAML reader and
// validate() use; docs/scenarios.md holds its Markdown output (a ctest keeps them equal).
// `omnidwa config SCENARIO [--set KEY=VALUE]...`: the settings a scenario resolves to.
// `omnidwa config --profiles`: the settings profiles (sim/profiles.hpp) and what each sets.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <iostream>

#include "command.hpp"
#include "omnidwa/config/schema.hpp"
#include "omnidwa/io/json.hpp"
#include "omnidwa/sim/profiles.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa/sim/scenario_settings.hpp"
#include "scenario_options.hpp"

namespace omnidwa::cli {
namespace {

struct ConfigArgs {
  std::string scenario;
  std::vector<std::string> sets;
  bool schema = false;
  bool json = false;
  bool profiles = false;
};

io::Json rows_json(const std::vector<config::SettingRow>& rows, bool values_only) {
  io::Json a = io::Json::array();
  for (const auto& r : rows) {
    io::Json j;
    j.set("key", r.key);
    j.set("type", r.type);
    j.set(values_only ? "value" : "default", r.default_value);
    if (!values_only) {
      j.set("unit", r.unit);
      j.set("allowed", r.allowed);
      j.set("doc", r.doc);
    }
    a.push(j);
  }
  return a;
}

int run(const ConfigArgs& a) {
  if (a.profiles) {
    if (!a.scenario.empty() || !a.sets.empty() || a.schema) throw std::runtime_error("config --profiles takes nothing else");
    for (const auto& p : sim::scenario_profiles()) {
      fmt::print("{}: {}\n", p.name, p.description);
      for (auto kv : p.settings) fmt::print("  {}\n", kv);
    }
    return 0;
  }
  if (a.schema) {
    if (!a.scenario.empty() || !a.sets.empty()) throw std::runtime_error("config --schema takes no scenario and no --set");
    const auto rows = config::schema_of<sim::ScenarioSpec>();
    if (a.json) std::cout << rows_json(rows, false).dump(2) << "\n";
    else std::cout << config::schema_markdown(rows);
    return 0;
  }
  if (a.scenario.empty()) throw std::runtime_error("config: give a scenario file, or --schema");
  sim::ScenarioSpec spec = sim::load_scenario(a.scenario, a.sets);
  std::vector<config::SettingRow> rows;
  config::SchemaCollector c(rows);
  describe(spec, c);
  if (a.json) {
    std::cout << rows_json(rows, true).dump(2) << "\n";
  } else {
    for (const auto& r : rows)
      if (r.type != "mapping" && !r.default_value.empty()) fmt::print("{} = {}\n", r.key, r.default_value);
  }
  return 0;
}

Registrar reg_config{{"config", "Print the scenario settings' reference table (--schema) or the settings a scenario resolves to",
               [](CLI::App& sub) -> std::function<int()> {
                 auto a = std::make_shared<ConfigArgs>();
                 sub.add_option("scenario", a->scenario, "Scenario YAML file (prints its resolved settings)");
                 add_set_option(sub, a->sets);
                 sub.add_flag("--schema", a->schema, "Print every setting: key, type, default, unit, allowed values, meaning");
                 sub.add_flag("--json", a->json, "JSON instead of Markdown / KEY = VALUE lines");
                 sub.add_flag("--profiles", a->profiles, "List the settings profiles (--profile NAME) and what each sets");
                 return [a] { return run(*a); };
               }}};

}  // namespace
}  // namespace omnidwa::cli
