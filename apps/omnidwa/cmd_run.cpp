// `omnidwa run [SCENARIO] [--seed N] [--set KEY=VALUE]... [--trial DIR/trial_NNN] [--out DIR] [--json]`:
// one closed-loop trial. --trial replays one trial of `omnidwa trials` exactly: its scenario and
// --set overrides (DIR/invocation.json), its seed (trial_NNN/summary.json) and the same
// per-trial randomisation (experiments::randomized) as the trials run.
#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "cli_ranges.hpp"
#include "command.hpp"
#include "interrupt.hpp"
#include "omnidwa/io/result_folder.hpp"
#include "omnidwa/io/json.hpp"
#include "omnidwa/io/map_cache.hpp"
#include "omnidwa/sim/path_check.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa/sim/scenario_runner.hpp"
#include "omnidwa/experiments/trials.hpp"
#include "paths.hpp"
#include "scenario_options.hpp"

namespace omnidwa::cli {
namespace {

struct RunInterrupted {};  // thrown from the per-cycle callback after SIGINT / SIGTERM

struct RunArgs {
  std::string scenario;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> sets;
  std::string trial;
  std::string out;
  std::string cache_dir;
  bool no_cache = false;
  bool json = false;
};

//! The scenario and seed of one trial of an `omnidwa trials` run, randomised as that run did.
struct Replay {
  std::filesystem::path file;
  std::vector<std::string> sets;
  std::uint64_t seed = 0;
};

Replay read_trial(const RunArgs& a) {
  const std::filesystem::path dir(a.trial);
  const io::Json summary = io::Json::load(dir / "summary.json");
  Replay r;
  r.seed = static_cast<std::uint64_t>(summary.get_int("seed"));
  const std::filesystem::path inv_file = invocation_file(dir.lexically_normal().parent_path());
  if (std::filesystem::exists(inv_file)) {
    const io::Json inv = io::Json::load(inv_file);
    r.file = inv.get_string("scenario_file");
    const io::Json sets = inv.get("set");
    for (std::size_t i = 0; i < sets.size(); ++i) r.sets.push_back(sets.at(i).as_string());
  } else if (a.scenario.empty()) {
    throw std::runtime_error(inv_file.string() + " not found: give the scenario file the trials ran");
  }
  if (!a.scenario.empty()) r.file = a.scenario;
  if (a.seed) throw std::runtime_error("--trial replays the trial's own seed; leave out --seed");
  for (const auto& s : a.sets) r.sets.push_back(s);  // after the trials run's own
  return r;
}

int run(const RunArgs& a) {
  std::filesystem::path file = a.scenario.empty() ? default_scenario_path() : std::filesystem::path(a.scenario);
  std::vector<std::string> sets = a.sets;
  std::optional<Replay> replay;
  if (!a.trial.empty()) {
    replay = read_trial(a);
    file = replay->file;
    sets = replay->sets;
  }
  sim::ScenarioSpec spec = sim::load_scenario(file, sets);
  const std::uint64_t seed = replay ? replay->seed : a.seed.value_or(spec.seed);
  if (replay) {  // exactly as trials runs each trial
    spec = experiments::randomized(spec, seed);
    spec.planner.threads = 1;
  }
  sim::TrialOptions opt;
  opt.out_dir = a.out.empty() ? std::filesystem::path("results") / "run" / spec.name : std::filesystem::path(a.out);
  if (!a.no_cache) opt.cache_dir = a.cache_dir.empty() ? io::default_cache_dir() : std::filesystem::path(a.cache_dir);
  const bool live = !a.json && ::isatty(STDOUT_FILENO);
  if (!a.json)
    fmt::print("omnidwa run: scenario '{}' ({}), seed {}{}\n", spec.name, file.string(), seed,
               replay ? ", replaying " + a.trial + " (randomised as in the trials run)" : std::string());
  if (live) {
    opt.on_cycle = [](const sim::TrialProgress& p) {
      fmt::print("\r  t {:6.1f} s  progress {:5.1f}/{:.1f} m  {:8s}  {:22s}  plan {:6.2f} ms ", p.time_s, p.progress_m,
                 p.path_length_m, to_string(p.mode), to_string(p.status), p.planning_time_ms);
      std::fflush(stdout);
    };
  }
  // The path against the static map the trial just built, as `omnidwa check-path` does: a
  // warning before the first cycle, not a stop.
  opt.on_static_map = [&spec, &file, &sets](const std::vector<Vec3>& points) {
    if (points.empty()) return;
    const sim::PathCheckResult pc = sim::check_path(spec.path, spec.vehicle, KdTreeMap(points), 0.05);
    if (!pc.first_collision) return;
    std::fflush(stdout);
    fmt::print(stderr,
               "omnidwa run: warning: the global path collides with the static map ({} of {} poses); first at {}; "
               "the planner will have to leave the path there (details: omnidwa check-path {}{})\n",
               pc.poses_in_collision, pc.poses, sim::describe(*pc.first_collision), file.string(),
               sets.empty() ? "" : " with the same --set options");
  };
  // One writer per folder; INCOMPLETE until summary.json is written; no old summary beside a
  // new log.
  io::ResultFolder folder(opt.out_dir, "omnidwa run");
  std::filesystem::remove(opt.out_dir / "summary.json");
  const std::atomic<bool>& stop = install_stop_handlers();
  opt.on_cycle = [&stop, show = opt.on_cycle](const sim::TrialProgress& p) {
    if (stop.load()) throw RunInterrupted{};
    if (show) show(p);
  };
  sim::TrialResult r;
  try {
    r = sim::run_trial(spec, seed, opt);
  } catch (const RunInterrupted&) {
    folder.mark_incomplete("interrupted by signal " + std::to_string(stop_signal()) +
                           ": log.jsonl is partial and there is no summary.json");
    std::fflush(stdout);
    fmt::print(stderr, "\nomnidwa run: interrupted (signal {}): {} is incomplete (marked {})\n", stop_signal(),
               opt.out_dir.string(), io::kIncompleteMarker);
    return stop_exit_status();
  }
  {  // the run's scenario (geometry, file, --set overrides) for `omnidwa view` and the report
    io::Json sj = experiments::scenario_geometry_json(spec);
    io::Json sj_sets = io::Json::array();
    for (const auto& s : sets) sj_sets.push(std::string_view(s));
    sj.set("set", sj_sets);
    io::write_text_file(opt.out_dir / "scenario.json", sj.dump(1) + "\n");
  }
  folder.complete();
  if (live) fmt::print("\n");
  if (a.json) {
    std::cout << sim::summary_json(r).dump(2) << "\n";
  } else {
    const auto& m = r.metrics;
    fmt::print("\n  {:<28} {}\n", "outcome", to_string(r.outcome));
    if (r.has_stop) fmt::print("  {:<28} {}\n", "stopped by", r.stop.text());
    fmt::print("  {:<28} {}\n", "ground-truth collisions", r.collisions);
    fmt::print("  {:<28} {:.3f} m (max {:.3f} m)\n", "mean cross-track error", m.cross_track_mean_m, m.cross_track_max_m);
    fmt::print("  {:<28} {:.2f} deg\n", "mean heading error", m.heading_error_mean_deg);
    fmt::print("  {:<28} {:.2f} deg\n", "mean look-ahead error", m.lookahead_error_mean_deg);
    fmt::print("  {:<28} {:.2f} m in {:.1f} s\n", "distance flown", m.distance_m, m.flight_time_s);
    fmt::print("  {:<28} {:.3f} m\n", "min ground-truth clearance", m.min_clearance_m);
    fmt::print("  {:<28} mean {:.2f}, p99 {:.2f}, max {:.2f} ms ({} cycles)\n", "planning time", m.planning_time_mean_ms,
               m.planning_time_p99_ms, m.planning_time_max_ms, m.planning_cycles);
    fmt::print("  {:<28} {:.2f} s ({:.0f}x real time)\n", "wall time", r.wall_time_s,
               r.wall_time_s > 0 ? m.flight_time_s / r.wall_time_s : 0.0);
    fmt::print("  {:<28} {}\n", "log and summary", opt.out_dir.string());
  }
  return r.outcome == sim::Outcome::Success ? 0 : 2;
}

Registrar reg_run{{"run", "Fly one closed-loop trial of a scenario (default: the shipped default scenario)",
               [](CLI::App& sub) -> std::function<int()> {
                 auto a = std::make_shared<RunArgs>();
                 sub.add_option("scenario", a->scenario, "Scenario YAML file (default: scenarios/default.yaml)");
                 sub.add_option("--seed", a->seed, "Random seed (default: the scenario's); no per-trial randomisation")
                     ->check(integer_in("--seed", 0));
                 add_set_option(sub, a->sets);
                 sub.add_option("--trial", a->trial,
                                "Replay one trial of `omnidwa trials` exactly: DIR/trial_NNN (its seed, the run's scenario, "
                                "--set overrides and randomisation)");
                 sub.add_option("--out", a->out, "Output folder for log.jsonl and summary.json (default results/run/NAME)");
                 sub.add_option("--cache-dir", a->cache_dir, "Static-map cache folder");
                 sub.add_flag("--no-cache", a->no_cache, "Do not read or write the static-map cache");
                 sub.add_flag("--json", a->json, "Print summary.json to stdout and nothing else");
                 return [a] { return run(*a); };
               }}};

}  // namespace
}  // namespace omnidwa::cli
