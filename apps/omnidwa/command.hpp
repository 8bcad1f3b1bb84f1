#pragma once
// Sub-command registry of the `omnidwa` CLI: each cmd_*.cpp registers itself with a
// static Registrar, so adding a sub-command touches no other file.
#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace omnidwa::cli {

//! setup() declares the sub-command's options on `sub` and returns the action to run.
struct Command {
  std::string name;
  std::string description;
  std::function<std::function<int()>(CLI::App& sub)> setup;
};

std::vector<Command>& registry();

struct Registrar {
  explicit Registrar(Command c) { registry().push_back(std::move(c)); }
};

}  // namespace omnidwa::cli
