#pragma once
// One closed-loop trial: the simulated vehicle (dynamics, actuators, velocity controller)
// flies the scenario's path under the 6D-DWA planner running at its period with compute
// latency, the world's true geometry checked against the vehicle at every physics step.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "omnidwa/autonomy_stack.hpp"
#include "omnidwa/blockage.hpp"
#include "omnidwa/io/json.hpp"
#include "omnidwa/sim/metrics.hpp"
#include "omnidwa/sim/scenario.hpp"

namespace omnidwa::sim {

struct TrialProgress {
  double time_s = 0;
  double progress_m = 0;
  double path_length_m = 0;
  PlanStatus status = PlanStatus::Ok;
  PlannerMode mode = PlannerMode::Standard;
  double planning_time_ms = 0;
};

struct TrialOptions {
  std::filesystem::path out_dir;      //!< log.jsonl and summary.json go here (empty: no files)
  std::filesystem::path cache_dir;    //!< static-map cache (empty: no cache)
  std::function<void(const TrialProgress&)> on_cycle;  //!< called after every planning cycle
  bool keep_trajectory = false;       //!< fill TrialResult::trajectory (one pose per cycle)
  //! Called once with O_obs (the known meshes' voxel map; empty without known meshes) right
  //! after it is built, before the first cycle: `omnidwa run` checks the path on it.
  std::function<void(const std::vector<Vec3>& static_points)> on_static_map;
};

struct TrialEvent {
  double time_s = 0;
  std::string what;
};

struct TrialResult {
  Outcome outcome = Outcome::Timeout;
  TrialMetrics metrics;
  int collisions = 0;       //!< ground-truth contacts (the first one ends the trial)
  double wall_time_s = 0;
  std::uint64_t seed = 0;
  std::string scenario;
  std::string experiment;                     //!< ScenarioSpec::experiment
  std::map<std::string, std::string> labels;  //!< ScenarioSpec::labels
  std::size_t static_points = 0;  //!< |O_obs| of the whole map
  std::vector<TrialEvent> events;
  //! Outcome stalled or blocked: where, and what blocked it (the Stalled / Blocked transition's
  //! blockage); has_stop false otherwise.
  bool has_stop = false;
  Blockage stop;
  std::vector<Pose> trajectory;
  std::vector<double> trajectory_time_s;
  std::vector<PlannerMode> trajectory_mode;
};

//! Runs one trial of `spec` with `seed` (the scenario's own seed is ignored in favour of it).
//! Deterministic for a given spec and seed when latency is Fixed. Throws for setup errors
//! (unreadable meshes, invalid spec) with a message naming the file or field.
TrialResult run_trial(const ScenarioSpec& spec, std::uint64_t seed, const TrialOptions& options = {});

//! The AutonomyStack's configuration for a scenario: the one mapping from ScenarioSpec, used by
//! run_trial and by the ROS planner node (so that both fly the same stack).
AutonomyStackConfig autonomy_stack_config(const ScenarioSpec& spec);

//! summary.json: outcome, collisions, metrics, planning_time_ms {mean, p99, max}, wall time,
//! seed, scenario, experiment, labels.
io::Json summary_json(const TrialResult& r);
//! Scenario labels as a JSON object (summary.json, trials.json, scenario.json).
io::Json labels_json(const std::map<std::string, std::string>& labels);

}  // namespace omnidwa::sim
