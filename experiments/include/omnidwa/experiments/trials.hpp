#pragma once
// Monte-Carlo trials of one scenario (omnidwa trials; paper section III reports success rates
// and averaged metrics over repeated runs): per-trial seeds, the scenario's randomisation,
// parallel execution (TBB) with results that do not depend on the thread count, and the
// summary (success rate with its Wilson interval, mean / median / p95 of every metric).
#include <array>
#include <atomic>
#include <optional>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "omnidwa/io/json.hpp"
#include "omnidwa/sim/scenario.hpp"
#include "omnidwa/sim/scenario_runner.hpp"
#include "omnidwa/experiments/statistics.hpp"

namespace omnidwa::experiments {

//! The splitmix64 output function (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
std::uint64_t splitmix64(std::uint64_t x);

//! Seed of trial `index` (0-based): splitmix64(base_seed + index), masked to 63 bits so that
//! it is a non-negative JSON integer and can be given back to `--seed`. Depends only on the
//! base seed and the index (never on the thread count or the order trials finish in).
std::uint64_t trial_seed(std::uint64_t base_seed, int index);

//! The scenario with its RandomizationSpec applied for one trial. The draws come from a
//! std::mt19937_64 seeded with splitmix64(trial_seed ^ 0x52414e444f4d495a) (decorrelated from
//! the planner's own stream, which run_trial seeds with the trial seed itself), as uniform
//! values in [-h, h] built from the raw 64-bit outputs (no std::distribution, so the numbers
//! are the same with every standard library). Draw order, always the same whichever jitters
//! are zero (so enabling one jitter never changes another's values):
//!   1. start position offset x, y, z  (half-widths randomization.start_position_m)
//!   2. start yaw offset about WORLD z  (half-width randomization.start_yaw_deg)
//!   3. per unknown box, centre offset x, y, z      (randomization.obstacle_position_m)
//!   4. per moving obstacle, p0_W offset x, y, z    (randomization.obstacle_position_m)
//! The start pose is `spec.start` when given, else the first waypoint; it is set (and
//! jittered) only when a start jitter is non-zero. Known meshes are never moved (they are the
//! planner's map). An all-zero RandomizationSpec returns the scenario unchanged.
sim::ScenarioSpec randomized(const sim::ScenarioSpec& spec, std::uint64_t trial_seed);

//! One finished trial, with the planner's progress along the path (for the grade's covered
//! distance, statistics.hpp).
struct TrialRecord {
  int index = 0;
  std::uint64_t seed = 0;
  sim::TrialResult result;          //!< trajectory only if TrialOptions::keep_trajectory
  double progress_m = 0.0;     //!< the planner's (monotonic) progress at the last cycle
  double path_length_m = 0.0;
  //! run_trial_tasks stopped it (or never started it) because TrialsControl::stop was set:
  //! the result is not a trial's outcome and is never summarised.
  bool interrupted = false;
  //! progress_m / path_length_m clamped to [0, 1]; exactly 1 for a successful trial.
  double progress_ratio() const;
  //! The inputs of grade_trial().
  GradedTrial graded() const;
};

//! A named per-trial metric: every field of TrialMetrics (same names as summary.json) plus
//! progress_m, progress_ratio and wall_time_s. The one list that trials_json, the summary
//! statistics and the sweep files share (add a metric here once).
struct TrialMetricField {
  const char* name;
  double (*get)(const TrialRecord&);
  void (*set)(TrialRecord&, double);
  bool deterministic;  //!< false for wall-clock measurements (planning and wall times)
};
const std::vector<TrialMetricField>& trial_metric_fields();

struct TrialsSummary {
  std::string scenario;
  std::string experiment;                     //!< ScenarioSpec::experiment (run_trials)
  std::map<std::string, std::string> labels;  //!< ScenarioSpec::labels (run_trials)
  std::uint64_t base_seed = 0;
  int trials = 0;
  int successes = 0;
  double success_rate = 0.0;   //!< successes / trials (0 when no trials)
  double wilson_low = 0.0;     //!< 95 % Wilson score interval (z = 1.959964)
  double wilson_high = 1.0;
  std::array<int, 5> outcomes{};  //!< count per Outcome (success, collision, timeout, stalled, blocked)
  //! mean / median / p95 over ALL trials (whatever their outcome), per metric, in
  //! trial_metric_fields() order.
  std::vector<std::pair<std::string, MetricStats>> metrics;
  std::vector<TrialRecord> per_trial;  //!< ordered by index

  int outcome_count(sim::Outcome o) const { return outcomes[static_cast<int>(o)]; }
  //! Throws std::out_of_range naming the metric when absent.
  const MetricStats& metric(std::string_view name) const;
};

//! Summary statistics of finished trials (sorted by index first).
TrialsSummary summarize_trials(std::vector<TrialRecord> records, std::string scenario = {},
                               std::uint64_t base_seed = 0);

//! One unit of parallel work: trial `index` of `spec` (randomised with `seed`).
struct TrialTask {
  const sim::ScenarioSpec* spec = nullptr;
  int index = 0;
  std::uint64_t seed = 0;
  std::filesystem::path out_dir;  //!< this trial's log.jsonl, summary.json, scenario.json, trial.json (empty: none)
  std::uint64_t scenario_hash = 0;  //!< recorded in trial.json (scenario_hash())
};

//! The last file a trial writes into its folder (atomically): trial_record_json plus
//! "scenario_hash" (16 hex digits). Its presence means the trial finished.
inline constexpr const char* kTrialRecordFile = "trial.json";

//! What a trial's outcome depends on besides its seed, as FNV-1a 64: every described setting
//! (the values `omnidwa config` prints), the geometry (scenario_geometry_json: start, path,
//! world), and the bytes of the vehicle file and of every mesh. `trials --resume` reuses a
//! finished trial only when its seed and this hash match.
std::uint64_t scenario_hash(const sim::ScenarioSpec& spec);

//! The finished trial recorded in dir/trial.json when the file exists, parses, and holds this
//! index, seed and scenario hash; nullopt otherwise (missing, partial, another scenario).
std::optional<TrialRecord> read_finished_trial(const std::filesystem::path& dir, int index, std::uint64_t seed,
                                               std::uint64_t scenario_hash);

//! How run_trials_controlled() may be steered from outside.
struct TrialsControl {
  //! Reuse the finished trials of the output folder (read_finished_trial); run the rest.
  bool resume = false;
  //! When it becomes true (e.g. set by a SIGINT handler) no new trial starts and running
  //! trials stop at their next planning cycle; finished ones are kept.
  const std::atomic<bool>* stop = nullptr;
};

struct TrialsRun {
  TrialsSummary summary;        //!< of every trial when complete; of the finished ones otherwise
  int reused = 0;               //!< finished trials taken from the folder (resume)
  int ran = 0;                  //!< trials run now to the end
  bool interrupted = false;     //!< stop was set before every trial finished
  std::vector<int> unfinished;  //!< indices of the trials that did not finish
};

//! Runs the tasks on a tbb::task_arena of `jobs` threads (jobs >= 1), each trial on one
//! thread (the planner's own threads are set to 1; its results do not depend on them).
//! Result i belongs to task i whatever the thread count or finishing order, so everything
//! but the wall-clock metrics is identical for every `jobs` (with fixed latency; with
//! `latency.mode: measured` runs depend on the machine's speed). `progress(done, n)` is
//! called after each trial, serialised under a lock, from a worker thread; it may be empty.
//! `options.on_cycle` (if any) is called from worker threads concurrently; options.out_dir
//! is ignored (each task names its own). Rethrows the first trial's setup error.
//! With `stop` (see TrialsControl::stop) the records of the trials it cut short or never
//! started have interrupted = true. A task with an out_dir writes trial.json last.
std::vector<TrialRecord> run_trial_tasks(std::span<const TrialTask> tasks, int jobs,
                                         const std::function<void(int done, int n)>& progress,
                                         const sim::TrialOptions& options = {}, const std::atomic<bool>* stop = nullptr);

//! N trials of `spec`: trial i has seed trial_seed(base_seed, i) and the scenario randomised
//! with it (randomized()). When per_trial_options_template.out_dir is set, trial i writes
//! log.jsonl, summary.json and scenario.json to out_dir/trial_NNN (trial_dir_name).
TrialsSummary run_trials(const sim::ScenarioSpec& spec, int n, int jobs, std::uint64_t base_seed,
                         const std::function<void(int done, int n)>& progress = {},
                         const sim::TrialOptions& per_trial_options_template = {});

//! run_trials with the output folder's trial folders managed for crash safety: each trial's
//! folder is removed before it runs (no stale log beside a new one), trial folders with an
//! index >= n are removed, and with control.resume finished trials whose seed and scenario
//! hash match are reused instead. The same trials.json as an uninterrupted run (every
//! deterministic field). Needs per_trial_options_template.out_dir for resume.
TrialsRun run_trials_controlled(const sim::ScenarioSpec& spec, int n, int jobs, std::uint64_t base_seed,
                                const std::function<void(int done, int n)>& progress,
                                const sim::TrialOptions& per_trial_options_template, const TrialsControl& control);

//! "trial_000", "trial_001", ... (at least three digits).
std::string trial_dir_name(int index);

//! trials.json: scenario, base_seed, trials, successes, success_rate, wilson_low,
//! wilson_high, outcomes {success, collision, timeout, stalled, blocked}, metrics {NAME: {mean,
//! median, p95}}, per_trial [trial_record_json...].
io::Json trials_json(const TrialsSummary& s);

//! {index, seed, outcome, collisions, metrics {NAME: value}}.
io::Json trial_record_json(const TrialRecord& r);
//! The inverse of trial_record_json (metrics it lacks stay 0; null reads as NaN). Throws
//! std::runtime_error naming the missing or bad key.
TrialRecord trial_record_from_json(const io::Json& j);
//! sim::Outcome from its name (to_string); std::invalid_argument naming the value otherwise.
sim::Outcome outcome_from_string(std::string_view name);

//! What tools/report.py draws of a scenario: name, file, start pose, path waypoints
//! {p: [x, y, z], q: [w, x, y, z]}, world {known_meshes: [absolute paths], unknown_meshes,
//! unknown_boxes: [{center, size, q}], moving: [{kind, p0, v, radius_m, size, start_time_s}]},
//! planner {weights {standard {goal..face}, agile {..}}, samples, sampler, horizon_s}.
io::Json scenario_geometry_json(const sim::ScenarioSpec& spec);

}  // namespace omnidwa::experiments
