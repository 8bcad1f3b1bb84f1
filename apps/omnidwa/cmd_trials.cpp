// `omnidwa trials SCENARIO -n N [-j J] [--seed S] [--set KEY=VALUE]... [--out DIR] [--json]`: N Monte-Carlo trials
// of a scenario in parallel (randomised per the scenario's `randomization:`), their success
// rate with its 95 % Wilson interval, and mean / median / p95 of every metric.
#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>

#include "cli_ranges.hpp"
#include "command.hpp"
#include "interrupt.hpp"
#include "omnidwa/io/result_folder.hpp"
#include "omnidwa/io/json.hpp"
#include "scenario_options.hpp"
#include "omnidwa/io/map_cache.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa/experiments/trials.hpp"

namespace omnidwa::cli {
namespace {

struct TrialsArgs {
  std::string scenario;
  std::vector<std::string> sets;
  int n = 0;
  int jobs = 0;
  std::optional<std::uint64_t> seed;
  std::string out;
  std::string cache_dir;
  bool no_cache = false;
  bool no_logs = false;
  bool resume = false;
  bool json = false;
};

int default_jobs() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

std::string progress_bar(int done, int n, double elapsed_s) {
  constexpr int kWidth = 30;
  const int fill = n > 0 ? done * kWidth / n : kWidth;
  std::string bar(static_cast<std::size_t>(fill), '#');
  bar.resize(kWidth, '.');
  const double eta = done > 0 ? elapsed_s * (n - done) / done : 0.0;
  return fmt::format("\r  [{}] {}/{} trials  {:.0f} s elapsed, ~{:.0f} s left ", bar, done, n, elapsed_s, eta);
}

int run(const TrialsArgs& a) {
  const std::filesystem::path file(a.scenario);
  const sim::ScenarioSpec spec = sim::load_scenario(file, a.sets);
  const std::uint64_t seed = a.seed.value_or(spec.seed);
  const int jobs = a.jobs > 0 ? a.jobs : default_jobs();
  const std::filesystem::path out = a.out.empty() ? std::filesystem::path("results") / "trials" / spec.name : std::filesystem::path(a.out);
  sim::TrialOptions opt;
  if (!a.no_cache) opt.cache_dir = a.cache_dir.empty() ? io::default_cache_dir() : std::filesystem::path(a.cache_dir);
  if (!a.no_logs) opt.out_dir = out;
  if (a.resume && a.no_logs) throw std::invalid_argument("--resume needs the per-trial folders: leave out --no-logs");
  // One writer per folder (a second is refused), INCOMPLETE until trials.json is written, and
  // no old trials.json beside new trial folders.
  io::ResultFolder folder(out, "omnidwa trials");
  std::filesystem::remove(out / "trials.json");
  io::write_text_file(out / "scenario.json", experiments::scenario_geometry_json(spec).dump(1) + "\n");
  {  // what `omnidwa run --trial OUT/trial_NNN` needs to replay one trial
    io::Json sets = io::Json::array();
    for (const auto& s : a.sets) sets.push(std::string_view(s));
    io::Json inv;
    inv.set("scenario_file", std::filesystem::absolute(file).lexically_normal().string());
    inv.set("set", sets);
    inv.set("base_seed", static_cast<std::int64_t>(seed));
    io::write_text_file(invocation_file(out), inv.dump(2) + "\n");
  }

  const bool live = !a.json && ::isatty(STDOUT_FILENO);
  if (!a.json)
    fmt::print("omnidwa trials: scenario '{}' ({}), {} trials, base seed {}, {} thread(s){}\n", spec.name, file.string(), a.n,
               seed, jobs, a.resume ? ", resuming" : "");
  const auto t0 = std::chrono::steady_clock::now();
  std::function<void(int, int)> progress;
  if (live) {
    progress = [t0](int done, int n) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      fmt::print("{}", progress_bar(done, n, el));
      std::fflush(stdout);
    };
    progress(0, a.n);
  }
  experiments::TrialsControl control;
  control.resume = a.resume;
  control.stop = &install_stop_handlers();
  const experiments::TrialsRun tr = experiments::run_trials_controlled(spec, a.n, jobs, seed, progress, opt, control);
  const experiments::TrialsSummary& s = tr.summary;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (live) fmt::print("\n");
  if (tr.interrupted) {
    const std::string why = fmt::format("interrupted by signal {} with {} of {} trials finished ({} unfinished); "
                                        "no trials.json. Finish with: omnidwa trials ... --out {} --resume",
                                        stop_signal(), a.n - static_cast<int>(tr.unfinished.size()), a.n,
                                        tr.unfinished.size(), out.string());
    folder.mark_incomplete(why);
    std::fflush(stdout);
    fmt::print(stderr, "omnidwa trials: {}\n", why);
    return stop_exit_status();
  }
  const io::Json j = experiments::trials_json(s);
  io::write_text_file(out / "trials.json", j.dump(2) + "\n");
  folder.complete();
  if (a.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  fmt::print("\n  {:<26} {}/{} = {:.1f} % (95 % Wilson interval {:.1f} .. {:.1f} %)\n", "success rate", s.successes, s.trials,
             100.0 * s.success_rate, 100.0 * s.wilson_low, 100.0 * s.wilson_high);
  fmt::print("  {:<26} success {}, collision {}, timeout {}, stalled {}, blocked {}\n", "outcomes", s.outcome_count(sim::Outcome::Success),
             s.outcome_count(sim::Outcome::Collision), s.outcome_count(sim::Outcome::Timeout),
             s.outcome_count(sim::Outcome::Stalled), s.outcome_count(sim::Outcome::Blocked));
  fmt::print("\n  {:<26} {:>12} {:>12} {:>12} {:>12}\n", "metric (all trials)", "mean", "median", "p95", "max");
  for (const auto& [name, st] : s.metrics) {
    if (name == "samples" || name == "path_length_m") continue;
    fmt::print("  {:<26} {:>12.4g} {:>12.4g} {:>12.4g} {:>12.4g}\n", name, st.mean, st.median, st.p95, st.max);
  }
  if (a.resume) fmt::print("  {:<26} {} reused, {} run now\n", "resume", tr.reused, tr.ran);
  fmt::print("\n  {:<26} {:.1f} s ({} thread(s))\n", "wall time", wall, jobs);
  fmt::print("  {:<26} {}\n", "results", (out / "trials.json").string());
  if (!a.no_logs) fmt::print("  {:<26} {}\n", "per-trial logs", (out / "trial_NNN").string());
  return 0;
}

Registrar reg_trials{{"trials", "Run N randomised closed-loop trials of a scenario in parallel; success rate and metric statistics",
               [](CLI::App& sub) -> std::function<int()> {
                 auto a = std::make_shared<TrialsArgs>();
                 sub.add_option("scenario", a->scenario, "Scenario YAML file")->required();
                 add_set_option(sub, a->sets);
                 sub.add_option("-n,--trials", a->n, "Number of trials")->required()->check(integer_in("-n", 1, 2147483647));
                 sub.add_option("-j,--jobs", a->jobs, "Parallel trials (default: the number of cores)")->check(integer_in("-j", 1, 1024));
                 sub.add_option("--seed", a->seed, "Base seed; trial i uses splitmix64(seed + i) (default: the scenario's)")
                     ->check(integer_in("--seed", 0));
                 sub.add_option("--out", a->out, "Output folder: trials.json, scenario.json, invocation.json, trial_NNN/ (default results/trials/NAME)");
                 sub.add_option("--cache-dir", a->cache_dir, "Static-map cache folder");
                 sub.add_flag("--no-cache", a->no_cache, "Do not read or write the static-map cache");
                 sub.add_flag("--no-logs", a->no_logs, "Do not write the per-trial folders (log.jsonl, summary.json)");
                 sub.add_flag("--resume", a->resume,
                              "Reuse the finished trials in --out whose seed and scenario hash match; run the rest");
                 sub.add_flag("--json", a->json, "Print trials.json to stdout and nothing else");
                 return [a] { return run(*a); };
               }}};

}  // namespace
}  // namespace omnidwa::cli
