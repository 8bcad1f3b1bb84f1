// `omnidwa sweep SCENARIO --grid 'goal=10:50:10,head=0:40:10,...' [-n TRIALS_PER_CONFIG]
//  [-j J] [--set KEY=VALUE]... [--shard K/M] [--grading baseline|facing] [--out FILE.json] [--json]`:
// the paper's weight-tuning grid search (section III-C); sharded runs merge exactly
// (`omnidwa merge`).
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
#include "scenario_options.hpp"
#include "omnidwa/io/map_cache.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa/experiments/sweep.hpp"
#include "sweep_print.hpp"

namespace omnidwa::cli {
namespace {

struct SweepArgs {
  std::string scenario;
  std::vector<std::string> sets;
  std::string grid;
  int n = 1;
  int jobs = 0;
  std::optional<std::uint64_t> seed;
  std::string shard = "1/1";
  std::string grading = "baseline";
  std::string out;
  std::string cache_dir;
  bool no_cache = false;
  bool json = false;
};

int run(const SweepArgs& a) {
  const std::filesystem::path file(a.scenario);
  const sim::ScenarioSpec spec = sim::load_scenario(file, a.sets);
  experiments::SweepOptions o;
  o.grid = experiments::parse_weight_grid(a.grid);
  o.trials_per_config = a.n;
  o.jobs = a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  o.base_seed = a.seed.value_or(spec.seed);
  o.shard = experiments::parse_shard(a.shard);
  o.gradings = gradings_with_primary(a.grading);
  std::filesystem::path out = a.out;
  if (out.empty()) {
    std::string name = spec.name;
    if (o.shard.count > 1) name += fmt::format("-shard{}of{}", o.shard.index, o.shard.count);
    out = std::filesystem::path("results") / "sweep" / (name + ".json");
  }
  sim::TrialOptions opt;
  if (!a.no_cache) opt.cache_dir = a.cache_dir.empty() ? io::default_cache_dir() : std::filesystem::path(a.cache_dir);

  const auto configs = experiments::enumerate_grid(o.grid, spec.planner);
  int mine = 0;
  for (const auto& c : configs) mine += o.shard.contains(c.index);
  const bool live = !a.json && ::isatty(STDOUT_FILENO);
  if (!a.json)
    fmt::print("omnidwa sweep: scenario '{}', grid {} ({} configurations; shard {}: {}), {} trial(s) each, {} thread(s)\n",
               spec.name, o.grid.text, configs.size(), o.shard.text(), mine, o.trials_per_config, o.jobs);
  const auto t0 = std::chrono::steady_clock::now();
  std::function<void(int, int)> progress;
  if (live)
    progress = [t0](int done, int n) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      fmt::print("\r  {}/{} trials  {:.0f} s elapsed, ~{:.0f} s left ", done, n, el, done ? el * (n - done) / done : 0.0);
      std::fflush(stdout);
    };
  const experiments::SweepResult r = experiments::run_sweep(spec, o, progress, opt);
  if (live) fmt::print("\n");
  const io::Json j = experiments::sweep_json(r);
  if (!out.parent_path().empty()) std::filesystem::create_directories(out.parent_path());
  io::write_text_file(out, j.dump(1) + "\n");
  if (a.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  print_sweep_summary(r, out.string());
  return 0;
}

Registrar reg_sweep{{"sweep", "Grid search over the cost weights (paper III-C): grade every configuration, average the top 2 %",
               [](CLI::App& sub) -> std::function<int()> {
                 auto a = std::make_shared<SweepArgs>();
                 sub.add_option("scenario", a->scenario, "Scenario YAML file")->required();
                 sub.add_option("--grid", a->grid, "Weights to sweep: KEY=start:stop:step or KEY=value, comma-separated; "
                                                   "KEY = goal|path|head|look|clear|face or agile.KEY")->required();
                 add_set_option(sub, a->sets);
                 sub.add_option("-n,--trials", a->n, "Trials per configuration (default 1)")->check(integer_in("-n", 1, 2147483647));
                 sub.add_option("-j,--jobs", a->jobs, "Parallel trials (default: the number of cores)")->check(integer_in("-j", 1, 1024));
                 sub.add_option("--seed", a->seed, "Base seed: trial t of every configuration uses splitmix64(seed + t)")
                     ->check(integer_in("--seed", 0));
                 sub.add_option("--shard", a->shard, "Run only shard K of M: configurations i with i % M == K - 1 (default 1/1)");
                 sub.add_option("--grading", a->grading, "Primary trial grading (both are computed)")
                     ->check(CLI::IsMember({"baseline", "facing"}));
                 sub.add_option("--out", a->out, "Result file (default results/sweep/NAME[-shardKofM].json)");
                 sub.add_option("--cache-dir", a->cache_dir, "Static-map cache folder");
                 sub.add_flag("--no-cache", a->no_cache, "Do not read or write the static-map cache");
                 sub.add_flag("--json", a->json, "Print the result JSON to stdout and nothing else");
                 return [a] { return run(*a); };
               }}};

}  // namespace
}  // namespace omnidwa::cli
