// The `omnidwa` command line: sub-commands register themselves (command.hpp).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <iostream>

#include "command.hpp"

namespace omnidwa::cli {
std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}
}  // namespace omnidwa::cli

int main(int argc, char** argv) {
  // Line-buffered even into a file or pipe: an interrupted run keeps every line it printed.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  CLI::App app{"omnidwa: 6D Dynamic Window Approach planner for omnidirectional multirotors"};
  app.require_subcommand(0, 1);
  auto& cmds = omnidwa::cli::registry();
  std::sort(cmds.begin(), cmds.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  std::function<int()> action;
  std::vector<std::pair<CLI::App*, std::function<int()>>> actions;
  for (auto& c : cmds) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    actions.emplace_back(sub, c.setup(*sub));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (auto& [sub, act] : actions)
      if (sub->parsed()) return act();
    // No sub-command: the default main job is `run` when it exists, else help.
    for (auto& [sub, act] : actions)
      if (sub->get_name() == "run") return act();
    std::cout << app.help();
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "omnidwa: error: " << e.what() << "\n";
    return 1;
  }
}
