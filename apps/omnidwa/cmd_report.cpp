// `omnidwa report DIR [--scenario-dir D]...`: runs tools/report/ (Debian's /usr/bin/python3
// + matplotlib) on a results folder: PNG plots and DIR/report.md, the paper-vs-ours table.
// First, every run folder (summary.json) without a recorded scenario.json (older `omnidwa run`
// records none; `omnidwa trials` does) gets one, looked up by the summary's scenario name
// among the scenario files under the scenario folders (default: the shipped scenarios/),
// so that the plots can draw the exact global path and the known meshes. The written
// scenario.json says "inferred": true and names the file it came from. Then each single run
// folder gets its replay page (view.html, `omnidwa view`), which report.md links.
#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "command.hpp"
#include "omnidwa/io/json.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa/experiments/trials.hpp"
#include "paths.hpp"
#include "tool_paths.hpp"
#include "view_page.hpp"

namespace omnidwa::cli {
namespace {

struct ReportArgs {
  std::string dir;
  std::vector<std::string> scenario_dirs;
};

namespace fs = std::filesystem;

//! Writes scenario.json into every run folder of `dir` that has a summary.json but no
//! scenario.json of its own or in its parent (a trials folder), when a scenario of that
//! name exists under `scenario_dirs`. Returns how many it wrote.
int infer_run_scenarios(const fs::path& dir, const std::vector<fs::path>& scenario_dirs) {
  std::vector<fs::path> runs;
  for (const auto& e : fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied)) {
    if (!e.is_regular_file() || e.path().filename() != "summary.json") continue;
    const fs::path d = e.path().parent_path();
    if (fs::exists(d / "scenario.json") || fs::exists(d.parent_path() / "scenario.json")) continue;
    runs.push_back(d);
  }
  if (runs.empty()) return 0;
  std::map<std::string, fs::path> by_name;  // first file (sorted order) wins
  for (const auto& sd : scenario_dirs) {
    if (!fs::is_directory(sd)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(sd, fs::directory_options::skip_permission_denied))
      if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      try {
        by_name.emplace(sim::load_scenario(f).name, f);
      } catch (const std::exception&) {
        // not a scenario file (or a broken one): not a candidate
      }
    }
  }
  int written = 0;
  for (const auto& d : runs) {
    try {
      const std::string name = io::Json::load(d / "summary.json").get_string("scenario");
      const auto it = by_name.find(name);
      if (it == by_name.end()) continue;
      io::Json j = experiments::scenario_geometry_json(sim::load_scenario(it->second));
      j.set("inferred", true);
      j.set("inferred_from", fs::absolute(it->second).lexically_normal().string());
      io::write_text_file(d / "scenario.json", j.dump(1) + "\n");
      ++written;
    } catch (const std::exception& e) {
      fmt::print(stderr, "omnidwa report: {}: no scenario geometry ({})\n", d.string(), e.what());
    }
  }
  return written;
}

//! Runs argv[0] with argv (no shell) and returns its exit code.
int run_program(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& s : args) argv.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("report: fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    if (args[0].find('/') != std::string::npos) ::execv(argv[0], argv.data());
    else ::execvp(argv[0], argv.data());
    std::fprintf(stderr, "omnidwa report: cannot run %s: %s\n", argv[0], std::strerror(errno));
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(std::string("report: waitpid failed: ") + std::strerror(errno));
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

int run(const ReportArgs& a) {
  if (!std::filesystem::is_directory(a.dir)) throw std::runtime_error("report: " + a.dir + ": not a directory");
  // The report package (tools/report/: python3 runs its __main__.py).
  const std::filesystem::path script = tool_script_path("report");
  if (!std::filesystem::exists(script / "__main__.py"))
    throw std::runtime_error("report: " + (script / "__main__.py").string() +
                             ": not found (set OMNIDWA_TOOLS_DIR to the tools/ folder)");
  std::vector<fs::path> sdirs(a.scenario_dirs.begin(), a.scenario_dirs.end());
  if (sdirs.empty()) sdirs.push_back(default_scenario_path().parent_path());
  if (const int n = infer_run_scenarios(a.dir, sdirs); n > 0)
    fmt::print("omnidwa report: recorded the scenario geometry of {} run folder(s) (scenario.json)\n", n);
  if (const int n = write_run_pages(a.dir); n > 0)
    fmt::print("omnidwa report: wrote the replay page (view.html) of {} run folder(s)\n", n);
  std::fflush(stdout);
  const int rc = run_program({python_interpreter().string(), script.string(), a.dir});
  if (rc != 0) fmt::print(stderr, "omnidwa report: {} {} exited with {}\n", python_interpreter().string(), script.string(), rc);
  return rc;
}

Registrar reg_report{{"report", "Plot a results folder (trials, runs, sweeps, bench) and write report.md (paper vs ours)",
               [](CLI::App& sub) -> std::function<int()> {
                 auto a = std::make_shared<ReportArgs>();
                 sub.add_option("dir", a->dir, "Results folder (e.g. results/paper)")->required();
                 sub.add_option("--scenario-dir", a->scenario_dirs,
                                "Where to look up the scenarios of run folders by name (default: the shipped scenarios/)");
                 return [a] { return run(*a); };
               }}};

}  // namespace
}  // namespace omnidwa::cli
