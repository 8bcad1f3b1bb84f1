#include "omnidwa/experiments/trials.hpp"
#include "omnidwa/validation.hpp"
#include "omnidwa/config/schema.hpp"
#include "omnidwa/io/json.hpp"
#include "omnidwa/io/mesh_entry.hpp"
#include "omnidwa/io/yaml_util.hpp"
#include "omnidwa/sim/scenario_settings.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <random>
#include <stdexcept>
#include <type_traits>

namespace omnidwa::experiments {

using sim::MovingObstacleSpec;
using sim::Outcome;
using sim::RandomizationSpec;
using sim::ScenarioSpec;
using sim::TrialMetrics;
using sim::TrialOptions;
using sim::TrialProgress;

namespace {

constexpr double kDeg = kPi / 180.0;

//! Uniform in [-h, h] from one raw 64-bit draw (53 random mantissa bits).
double jitter(std::mt19937_64& rng, double h) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // [0, 1)
  return (2.0 * u - 1.0) * h;
}

Vec3 jitter3(std::mt19937_64& rng, const Vec3& h) {
  const double x = jitter(rng, h.x());
  const double y = jitter(rng, h.y());
  const double z = jitter(rng, h.z());
  return {x, y, z};
}

std::vector<double> vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
std::vector<double> vec(const Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }

io::Json pose_json(const Pose& T) {
  io::Json j;
  j.set("p", vec(T.p_W));
  j.set("q", vec(T.q_W_B));
  return j;
}

// Reading a metric back from JSON: an integer metric (samples, planning_cycles) out of its
// type's range is an error naming it (found by fuzz_sweep_json: 1.2e30 cast to size_t is UB).
template <class T>
T metric_from_json(const char* name, double v) {
  if constexpr (std::is_integral_v<T>) {
    if (!(v >= 0.0 && v <= 9007199254740992.0))  // 2^53: every such double is an exact integer value
      throw std::runtime_error(std::string("trial record: metrics.") + name + " must be in [0, 2^53], got " +
                               format_number(v));
    return static_cast<T>(v);
  } else {
    return static_cast<T>(v);
  }
}

#define OMNIDWA_METRIC(NAME, DET)                                                          \
  TrialMetricField {                                                                       \
    #NAME, [](const TrialRecord& r) { return static_cast<double>(r.result.metrics.NAME); }, \
        [](TrialRecord& r, double v) {                                                     \
          r.result.metrics.NAME = metric_from_json<decltype(r.result.metrics.NAME)>(#NAME, v); \
        },                                                                                 \
        DET                                                                                \
  }

}  // namespace

std::uint64_t splitmix64(std::uint64_t x) {
  std::uint64_t z = x + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t trial_seed(std::uint64_t base_seed, int index) {
  return splitmix64(base_seed + static_cast<std::uint64_t>(static_cast<std::int64_t>(index))) & 0x7fffffffffffffffULL;
}

ScenarioSpec randomized(const ScenarioSpec& spec, std::uint64_t seed) {
  const RandomizationSpec& rz = spec.randomization;
  const bool start_jitter = !rz.start_position_m.isZero() || rz.start_yaw_deg != 0.0;
  const bool obstacle_jitter = !rz.obstacle_position_m.isZero();
  if (!start_jitter && !obstacle_jitter) return spec;
  ScenarioSpec s = spec;
  std::mt19937_64 rng(splitmix64(seed ^ 0x52414e444f4d495aULL));
  const Vec3 dp = jitter3(rng, rz.start_position_m);
  const double dyaw = jitter(rng, rz.start_yaw_deg) * kDeg;
  if (start_jitter) {
    Pose start = spec.start ? *spec.start : Pose{spec.path.waypoints().front().p_W, spec.path.waypoints().front().q_W_B};
    start.p_W += dp;
    start.q_W_B = (Quat(Eigen::AngleAxisd(dyaw, Vec3::UnitZ())) * start.q_W_B).normalized();
    s.start = start;
  }
  for (auto& b : s.world.unknown_boxes) b.center_W += jitter3(rng, rz.obstacle_position_m);
  for (auto& m : s.world.moving) m.p0_W += jitter3(rng, rz.obstacle_position_m);
  return s;
}

double TrialRecord::progress_ratio() const {
  if (result.outcome == Outcome::Success) return 1.0;
  if (!(path_length_m > 0.0)) return 0.0;
  return std::clamp(progress_m / path_length_m, 0.0, 1.0);
}

GradedTrial TrialRecord::graded() const {
  const TrialMetrics& m = result.metrics;
  return {result.outcome, m.cross_track_mean_m, m.heading_error_mean_deg, m.lookahead_error_mean_deg, progress_ratio()};
}

const std::vector<TrialMetricField>& trial_metric_fields() {
  static const std::vector<TrialMetricField> fields = {
      OMNIDWA_METRIC(cross_track_mean_m, true),
      OMNIDWA_METRIC(cross_track_max_m, true),
      OMNIDWA_METRIC(heading_error_mean_deg, true),
      OMNIDWA_METRIC(lookahead_error_mean_deg, true),
      OMNIDWA_METRIC(distance_m, true),
      OMNIDWA_METRIC(flight_time_s, true),
      OMNIDWA_METRIC(min_clearance_m, true),
      OMNIDWA_METRIC(planning_time_mean_ms, false),
      OMNIDWA_METRIC(planning_time_p50_ms, false),
      OMNIDWA_METRIC(planning_time_p99_ms, false),
      OMNIDWA_METRIC(planning_time_max_ms, false),
      OMNIDWA_METRIC(samples, true),
      OMNIDWA_METRIC(planning_cycles, true),
      {"progress_m", [](const TrialRecord& r) { return r.progress_m; }, [](TrialRecord& r, double v) { r.progress_m = v; },
       true},
      {"path_length_m", [](const TrialRecord& r) { return r.path_length_m; },
       [](TrialRecord& r, double v) { r.path_length_m = v; }, true},
      // Derived (progress_m / path_length_m, 1 on success): written, never read back.
      {"progress_ratio", [](const TrialRecord& r) { return r.progress_ratio(); }, [](TrialRecord&, double) {}, true},
      {"wall_time_s", [](const TrialRecord& r) { return r.result.wall_time_s; },
       [](TrialRecord& r, double v) { r.result.wall_time_s = v; }, false},
  };
  return fields;
}

const MetricStats& TrialsSummary::metric(std::string_view name) const {
  for (const auto& [n, s] : metrics)
    if (n == name) return s;
  throw std::out_of_range("trials summary: no metric '" + std::string(name) + "'");
}

TrialsSummary summarize_trials(std::vector<TrialRecord> records, std::string scenario, std::uint64_t base_seed) {
  std::stable_sort(records.begin(), records.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
  TrialsSummary s;
  s.scenario = std::move(scenario);
  s.base_seed = base_seed;
  s.trials = static_cast<int>(records.size());
  for (const auto& r : records) ++s.outcomes[static_cast<int>(r.result.outcome)];
  s.successes = s.outcome_count(Outcome::Success);
  s.success_rate = s.trials > 0 ? static_cast<double>(s.successes) / s.trials : 0.0;
  const Interval w = wilson_interval(s.successes, s.trials);
  s.wilson_low = w.low;
  s.wilson_high = w.high;
  std::vector<double> values(records.size());
  for (const auto& f : trial_metric_fields()) {
    for (std::size_t i = 0; i < records.size(); ++i) values[i] = f.get(records[i]);
    s.metrics.emplace_back(f.name, summarize(values));
  }
  s.per_trial = std::move(records);
  return s;
}

std::string trial_dir_name(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "trial_%03d", index);
  return buf;
}

namespace {

// Thrown from the per-cycle callback when a stop was requested; caught per trial.
struct TrialInterrupted {};

std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

struct Fnv1a {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(std::string_view s) {
    for (const char c : s) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
    // Length-delimited, so ("ab", "c") and ("a", "bc") differ.
    const std::string n = "|" + std::to_string(s.size()) + "|";
    for (const char c : n) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  }
};

}  // namespace

std::uint64_t scenario_hash(const ScenarioSpec& spec) {
  Fnv1a f;
  std::vector<config::SettingRow> rows;
  config::SchemaCollector c(rows);
  describe(const_cast<ScenarioSpec&>(spec), c);
  for (const auto& r : rows) f.bytes(r.key + "=" + r.default_value);
  f.bytes(scenario_geometry_json(spec).dump());
  const auto file_bytes = [&](const std::filesystem::path& p) {
    if (p.empty()) return;
    try {
      f.bytes(io::read_text_file(p));
    } catch (const std::exception&) {
      f.bytes("(unreadable) " + p.string());
    }
  };
  file_bytes(spec.vehicle_file);
  for (const auto& m : spec.world.known_meshes) file_bytes(m.file), f.bytes(io::mesh_entry_key_bytes(m));
  for (const auto& m : spec.world.unknown_meshes) file_bytes(m.file), f.bytes(io::mesh_entry_key_bytes(m));
  return f.h;
}

std::optional<TrialRecord> read_finished_trial(const std::filesystem::path& dir, int index, std::uint64_t seed,
                                               std::uint64_t hash) {
  const auto file = dir / kTrialRecordFile;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return std::nullopt;
  try {
    const io::Json j = io::Json::load(file);
    if (!j.has("scenario_hash") || j.get_string("scenario_hash") != hex16(hash)) return std::nullopt;
    TrialRecord r = trial_record_from_json(j);
    if (r.index != index || r.seed != seed) return std::nullopt;
    return r;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable or partial: run it again
  }
}

std::vector<TrialRecord> run_trial_tasks(std::span<const TrialTask> tasks, int jobs,
                                         const std::function<void(int, int)>& progress, const TrialOptions& options,
                                         const std::atomic<bool>* stop) {
  if (jobs < 1) throw std::invalid_argument("trials: jobs must be >= 1, got " + std::to_string(jobs));
  const int n = static_cast<int>(tasks.size());
  std::vector<TrialRecord> out(tasks.size());
  std::mutex mutex;
  int done = 0;
  auto one = [&](int i) {
    const TrialTask& task = tasks[static_cast<std::size_t>(i)];
    if (!task.spec) throw std::invalid_argument("trials: task " + std::to_string(i) + " has no scenario");
    ScenarioSpec spec = randomized(*task.spec, task.seed);
    spec.planner.threads = 1;
    TrialRecord& rec = out[static_cast<std::size_t>(i)];
    rec.index = task.index;
    rec.seed = task.seed;
    rec.path_length_m = spec.path.length();
    if (stop && stop->load()) {
      rec.interrupted = true;
      return;
    }
    TrialOptions opt = options;
    opt.out_dir = task.out_dir;
    opt.on_cycle = [&rec, stop, user = options.on_cycle](const TrialProgress& p) {
      if (stop && stop->load()) throw TrialInterrupted{};
      rec.progress_m = p.progress_m;
      if (user) user(p);
    };
    try {
      rec.result = sim::run_trial(spec, task.seed, opt);
    } catch (const TrialInterrupted&) {
      rec.interrupted = true;
      return;
    }
    if (!task.out_dir.empty()) {
      io::write_text_file(task.out_dir / "scenario.json", scenario_geometry_json(spec).dump(1) + "\n");
      io::Json j = trial_record_json(rec);
      j.set("scenario_hash", hex16(task.scenario_hash));
      io::write_text_file(task.out_dir / kTrialRecordFile, j.dump(1) + "\n");  // last: the trial is finished
    }
    if (progress) {
      std::lock_guard<std::mutex> lock(mutex);
      progress(++done, n);
    }
  };
  if (n == 0) return out;
  tbb::task_arena arena(jobs);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, n, 1),
                      [&](const tbb::blocked_range<int>& r) {
                        for (int i = r.begin(); i != r.end(); ++i) one(i);
                      },
                      tbb::simple_partitioner());
  });
  return out;
}

TrialsSummary run_trials(const ScenarioSpec& spec, int n, int jobs, std::uint64_t base_seed,
                         const std::function<void(int, int)>& progress, const TrialOptions& tmpl) {
  if (n < 1) throw std::invalid_argument("trials: the number of trials must be >= 1, got " + std::to_string(n));
  throw_if_invalid(spec.validate(), "scenario '" + spec.name + "'");
  std::vector<TrialTask> tasks;
  tasks.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    TrialTask t{&spec, i, trial_seed(base_seed, i), {}};
    if (!tmpl.out_dir.empty()) t.out_dir = tmpl.out_dir / trial_dir_name(i);
    tasks.push_back(std::move(t));
  }
  TrialsSummary s = summarize_trials(run_trial_tasks(tasks, jobs, progress, tmpl), spec.name, base_seed);
  s.experiment = spec.experiment;
  s.labels = spec.labels;
  return s;
}

TrialsRun run_trials_controlled(const ScenarioSpec& spec, int n, int jobs, std::uint64_t base_seed,
                                const std::function<void(int, int)>& progress, const TrialOptions& tmpl,
                                const TrialsControl& control) {
  if (n < 1) throw std::invalid_argument("trials: the number of trials must be >= 1, got " + std::to_string(n));
  if (control.resume && tmpl.out_dir.empty())
    throw std::invalid_argument("trials: resume needs the per-trial folders (an output folder, not --no-logs)");
  throw_if_invalid(spec.validate(), "scenario '" + spec.name + "'");
  const std::uint64_t hash = scenario_hash(spec);
  TrialsRun run;
  std::vector<TrialRecord> records(static_cast<std::size_t>(n));
  std::vector<TrialTask> tasks;
  std::vector<int> task_index;
  std::error_code ec;
  if (!tmpl.out_dir.empty() && std::filesystem::is_directory(tmpl.out_dir, ec)) {
    // Trial folders beyond n belong to an earlier, larger run: never leave them beside this one.
    for (const auto& e : std::filesystem::directory_iterator(tmpl.out_dir)) {
      const std::string name = e.path().filename().string();
      int k = -1;
      if (e.is_directory() && name.rfind("trial_", 0) == 0 && std::sscanf(name.c_str() + 6, "%d", &k) == 1 &&
          trial_dir_name(k) == name && k >= n)
        std::filesystem::remove_all(e.path());
    }
  }
  for (int i = 0; i < n; ++i) {
    TrialTask t{&spec, i, trial_seed(base_seed, i), {}, hash};
    if (!tmpl.out_dir.empty()) {
      t.out_dir = tmpl.out_dir / trial_dir_name(i);
      if (control.resume)
        if (auto r = read_finished_trial(t.out_dir, i, t.seed, hash)) {
          records[static_cast<std::size_t>(i)] = std::move(*r);
          ++run.reused;
          continue;
        }
      std::filesystem::remove_all(t.out_dir);  // partial or stale: never a new log beside an old summary
    }
    tasks.push_back(std::move(t));
    task_index.push_back(i);
  }
  std::vector<TrialRecord> ran = run_trial_tasks(tasks, jobs, progress, tmpl, control.stop);
  std::vector<TrialRecord> finished;
  for (std::size_t k = 0; k < ran.size(); ++k) {
    if (ran[k].interrupted) {
      run.unfinished.push_back(task_index[k]);
      continue;
    }
    ++run.ran;
    records[static_cast<std::size_t>(task_index[k])] = std::move(ran[k]);
  }
  run.interrupted = !run.unfinished.empty();
  std::vector<char> missing(static_cast<std::size_t>(n), 0);
  for (const int i : run.unfinished) missing[static_cast<std::size_t>(i)] = 1;
  for (int i = 0; i < n; ++i)
    if (!missing[static_cast<std::size_t>(i)]) finished.push_back(std::move(records[static_cast<std::size_t>(i)]));
  run.summary = summarize_trials(std::move(finished), spec.name, base_seed);
  run.summary.experiment = spec.experiment;
  run.summary.labels = spec.labels;
  return run;
}

io::Json trial_record_json(const TrialRecord& r) {
  io::Json j;
  j.set("index", r.index);
  j.set("seed", static_cast<std::int64_t>(r.seed));
  j.set("outcome", to_string(r.result.outcome));
  j.set("collisions", r.result.collisions);
  io::Json m;
  for (const auto& f : trial_metric_fields()) m.set(f.name, f.get(r));
  j.set("metrics", m);
  return j;
}

Outcome outcome_from_string(std::string_view name) {
  for (Outcome o : {Outcome::Success, Outcome::Collision, Outcome::Timeout, Outcome::Stalled, Outcome::Blocked})
    if (name == to_string(o)) return o;
  throw std::invalid_argument("unknown outcome '" + std::string(name) + "' (valid: success, collision, timeout, stalled)");
}

TrialRecord trial_record_from_json(const io::Json& j) {
  TrialRecord r;
  const std::int64_t index = j.get_int("index");
  if (index < 0 || index > std::numeric_limits<int>::max())
    throw std::runtime_error("trial record: index " + std::to_string(index) + " is out of range");
  r.index = static_cast<int>(index);
  if (j.get_int("seed") < 0) throw std::runtime_error("trial record: seed must be >= 0, got " + std::to_string(j.get_int("seed")));
  r.seed = static_cast<std::uint64_t>(j.get_int("seed"));
  try {
    r.result.outcome = outcome_from_string(j.get_string("outcome"));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("trial record: ") + e.what());
  }
  r.result.seed = r.seed;
  if (j.has("collisions")) {
    const std::int64_t c = j.get_int("collisions");
    if (c < 0 || c > std::numeric_limits<int>::max())
      throw std::runtime_error("trial record: collisions must be in [0, 2147483647], got " + std::to_string(c));
    r.result.collisions = static_cast<int>(c);
  }
  const io::Json m = j.get("metrics");
  for (const auto& f : trial_metric_fields())
    if (m.has(f.name)) f.set(r, m.get_double(f.name));
  return r;
}

io::Json trials_json(const TrialsSummary& s) {
  io::Json j;
  j.set("scenario", s.scenario);
  j.set("experiment", s.experiment);
  j.set("labels", sim::labels_json(s.labels));
  j.set("base_seed", static_cast<std::int64_t>(s.base_seed));
  j.set("trials", s.trials);
  j.set("successes", s.successes);
  j.set("success_rate", s.success_rate);
  j.set("wilson_low", s.wilson_low);
  j.set("wilson_high", s.wilson_high);
  io::Json o;
  for (Outcome k : {Outcome::Success, Outcome::Collision, Outcome::Timeout, Outcome::Stalled, Outcome::Blocked})
    o.set(to_string(k), s.outcome_count(k));
  j.set("outcomes", o);
  io::Json m;
  for (const auto& [name, st] : s.metrics) {
    io::Json e;
    e.set("mean", st.mean).set("median", st.median).set("p95", st.p95).set("max", st.max);
    m.set(name, e);
  }
  j.set("metrics", m);
  io::Json per = io::Json::array();
  for (const auto& r : s.per_trial) per.push(trial_record_json(r));
  j.set("per_trial", per);
  return j;
}

io::Json scenario_geometry_json(const ScenarioSpec& spec) {
  io::Json j;
  j.set("name", spec.name);
  j.set("experiment", spec.experiment);
  j.set("labels", sim::labels_json(spec.labels));
  j.set("file", spec.file.empty() ? std::string() : std::filesystem::absolute(spec.file).lexically_normal().string());
  const Waypoint& w0 = spec.path.waypoints().front();
  j.set("start", pose_json(spec.start ? *spec.start : Pose{w0.p_W, w0.q_W_B}));
  io::Json path = io::Json::array();
  for (const auto& w : spec.path.waypoints()) path.push(pose_json({w.p_W, w.q_W_B}));
  j.set("path", path);
  io::Json world;
  auto files = [](const std::vector<io::MeshEntry>& v) {
    io::Json a = io::Json::array();
    for (const auto& e : v) a.push(io::mesh_entry_json(e));
    return a;
  };
  world.set("known_meshes", files(spec.world.known_meshes));
  world.set("unknown_meshes", files(spec.world.unknown_meshes));
  io::Json boxes = io::Json::array();
  for (const auto& b : spec.world.unknown_boxes)
    boxes.push(io::Json().set("center", vec(b.center_W)).set("size", vec(b.size_m)).set("q", vec(b.q_W)));
  world.set("unknown_boxes", boxes);
  io::Json moving = io::Json::array();
  for (const auto& m : spec.world.moving) {
    io::Json e;
    e.set("kind", m.kind == MovingObstacleSpec::Box ? "box" : "sphere");
    e.set("p0", vec(m.p0_W)).set("v", vec(m.v_W)).set("radius_m", m.radius_m).set("size", vec(m.size_m));
    e.set("start_time_s", m.start_time_s);
    moving.push(e);
  }
  world.set("moving", moving);
  j.set("world", world);
  auto weights = [](const CostWeights& w) {
    io::Json e;
    const auto a = w.as_array();
    for (int t = 0; t < kCostTermCount; ++t) e.set(to_string(static_cast<CostTermId>(t)), a[t]);
    return e;
  };
  j.set("planner.weights.standard", weights(spec.planner.standard));
  j.set("planner.weights.agile", weights(spec.planner.agile));
  j.set("planner.samples", spec.planner.sampler.samples);
  j.set("planner.sampler", spec.planner.sampler.kind == SamplerKind::Uniform ? "uniform" : "adaptive");
  j.set("planner.horizon_s", spec.planner.horizon_s);
  j.set("planner.exploration_ratio", spec.planner.sampler.exploration_ratio);
  j.set("planner.focused_ratio", spec.planner.sampler.focused_ratio);
  j.set("planner.boundary_ratio", spec.planner.sampler.boundary_ratio);
  j.set("planner.focused_sigma", spec.planner.sampler.focused_sigma);
  return j;
}

}  // namespace omnidwa::experiments
