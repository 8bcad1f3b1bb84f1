#include "omnidwa/experiments/sweep_runner.hpp"

#include <filesystem>

#include "omnidwa/experiments/sweep_ranking.hpp"
#include "omnidwa/experiments/trials.hpp"
#include "omnidwa/validation.hpp"

namespace omnidwa::experiments {

std::vector<std::string> SweepOptions::validate() const {
  std::vector<std::string> p;
  if (grid.axes.empty()) p.push_back("sweep.grid: no axes");
  if (trials_per_config < 1) p.push_back("sweep.trials_per_config must be >= 1, got " + std::to_string(trials_per_config));
  if (jobs < 1) p.push_back("sweep.jobs must be >= 1, got " + std::to_string(jobs));
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) p.push_back("sweep.shard must be K/M with 1 <= K <= M, got " + shard.text());
  if (gradings.empty()) p.push_back("sweep.gradings: at least one grading");
  for (const auto& g : gradings)
    for (const auto& e : g.validate()) p.push_back(e);
  if (!(top_fraction > 0.0 && top_fraction <= 1.0)) p.push_back("sweep.top_fraction must be in (0, 1], got " + std::to_string(top_fraction));
  return p;
}

SweepResult run_sweep(const sim::ScenarioSpec& spec, const SweepOptions& o, const std::function<void(int, int)>& progress,
                      const sim::TrialOptions& per_trial_options) {
  throw_if_invalid(o.validate(), "sweep");
  throw_if_invalid(spec.validate(), "scenario '" + spec.name + "'");
  const std::vector<SweepConfig> all = enumerate_grid(o.grid, spec.planner);
  SweepResult r;
  r.scenario = spec.name;
  r.scenario_file = spec.file.empty() ? std::string() : std::filesystem::absolute(spec.file).lexically_normal().string();
  r.grid = o.grid.text;
  for (const auto& a : o.grid.axes) r.axes.push_back(a.key);
  r.trials_per_config = o.trials_per_config;
  r.base_seed = o.base_seed;
  r.shard = o.shard;
  r.total_configs = static_cast<int>(all.size());
  r.top_fraction = o.top_fraction;
  for (const auto& c : all)
    if (o.shard.contains(c.index)) r.configs.push_back({c, {}});
  std::vector<sim::ScenarioSpec> specs;
  specs.reserve(r.configs.size());
  for (const auto& c : r.configs) {
    sim::ScenarioSpec s = spec;
    s.planner.standard = c.config.standard;
    s.planner.agile = c.config.agile;
    specs.push_back(std::move(s));
  }
  std::vector<TrialTask> tasks;
  for (std::size_t c = 0; c < specs.size(); ++c)
    for (int t = 0; t < o.trials_per_config; ++t) tasks.push_back({&specs[c], t, trial_seed(o.base_seed, t), {}});
  sim::TrialOptions opt = per_trial_options;
  opt.out_dir.clear();
  std::vector<TrialRecord> records = run_trial_tasks(tasks, o.jobs, progress, opt);
  for (std::size_t i = 0; i < records.size(); ++i)
    r.configs[i / static_cast<std::size_t>(o.trials_per_config)].trials.push_back(std::move(records[i]));
  rank_sweep(r, o.gradings);
  return r;
}

}  // namespace omnidwa::experiments
