// Bad sweep files and interrupted trials (docs/reliability.md, issue #15): a result file that
// is not one consistent shard of one sweep is refused naming the field; an interrupted trials
// run keeps its finished trials and a resumed run gives the same trials.json.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>

#include "omnidwa/experiments/sweep.hpp"
#include "omnidwa/experiments/trials.hpp"
#include "omnidwa_test_support.hpp"
#include "small_scenario.hpp"

using namespace omnidwa;
using namespace omnidwa::experiments;
using ::testing::HasSubstr;
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace fs = std::filesystem;

namespace {

// A hand-made consistent shard 1/2 of the grid goal=20:40:20,head=10:30:20 (4 configurations:
// shard 1/2 holds 0 and 2), one trial each.
SweepResult shard_one() {
  SweepResult r;
  r.scenario = "small";
  r.grid = parse_weight_grid("goal=20:40:20,head=10:30:20").text;
  r.axes = {"goal", "head"};
  r.trials_per_config = 1;
  r.shard = {1, 2};
  r.total_configs = 4;
  const auto configs = enumerate_grid(parse_weight_grid(r.grid), PlannerConfig{});
  for (const int i : {0, 2}) {
    ConfigResult c;
    c.config = configs[static_cast<std::size_t>(i)];
    TrialRecord t;
    t.index = 0;
    t.seed = 11;
    t.result.outcome = sim::Outcome::Success;
    t.result.metrics.cross_track_mean_m = 0.1 * (i + 1);
    c.trials = {t};
    r.configs.push_back(c);
  }
  rank_sweep(r, {GradingWeights::baseline()});
  return r;
}

// sweep_from_json's error on `r` written out ("" when it reads).
std::string read_error(const SweepResult& r) {
  try {
    sweep_from_json(io::Json::parse(sweep_json(r).dump(), "s.json"), "s.json");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(BadInputs, ConsistentShardReads) { EXPECT_EQ(read_error(shard_one()), ""); }

// Issue #15, silent result 4: each of these was accepted by merge.
TEST(BadInputs, SweepFileMustBeOneConsistentShard) {
  SweepResult r = shard_one();
  r.shard = {3, 2};
  EXPECT_THAT(read_error(r), HasSubstr("s.json: shard.index must be in [1, shard.count = 2], got 3"));

  r = shard_one();
  r.configs[1].config.standard.goal = 30;  // not a value of the grid
  r.configs[1].config.values[0] = 30;
  EXPECT_THAT(read_error(r), HasSubstr("configuration 2: weight goal = 30 is not a value of the grid"));

  r = shard_one();
  r.configs[1].config.standard.look = 99;  // off the grid's axes, differs from configuration 0
  EXPECT_THAT(read_error(r), HasSubstr("configuration 2: weight look = 99 is not on the grid, yet differs"));

  r = shard_one();
  r.configs[0].trials.clear();  // 0 trials: a null grade in a "complete" file
  EXPECT_THAT(read_error(r), HasSubstr("configuration 0: 0 trials, trials_per_config is 1"));

  r = shard_one();
  r.configs[0].trials[0].result.metrics.cross_track_mean_m = -5;  // would win the ranking
  EXPECT_THAT(read_error(r), HasSubstr("configuration 0, trial 0: metric cross_track_mean_m must be >= 0 (or null), got -5"));

  r = shard_one();
  r.configs[1].config.index = 1;  // belongs to shard 2/2
  EXPECT_THAT(read_error(r), HasSubstr("configuration 1 does not belong to shard 1/2"));

  r = shard_one();
  r.total_configs = 9;
  EXPECT_THAT(read_error(r), HasSubstr("total_configs must be in [1, 4]"));

  r = shard_one();
  r.trials_per_config = 0;
  EXPECT_THAT(read_error(r), HasSubstr("trials_per_config must be >= 1, got 0"));
}

// Found by fuzz_sweep_json (round 2 session 5): an integer metric beyond its type's range
// (planning_cycles 1.2e30 cast to size_t: undefined behaviour, caught by UBSan) is an error
// naming the metric; the largest exact integer still reads.
TEST(BadInputs, IntegerMetricOutOfRangeIsNamed) {
  const std::string good = sweep_json(shard_one()).dump();
  auto with_cycles = [&](const std::string& v) {
    std::string t = good;
    const std::string key = "\"planning_cycles\":";
    const std::size_t at = t.find(key);
    EXPECT_NE(at, std::string::npos);
    const std::size_t end = t.find_first_of(",}", at);
    t.replace(at + key.size(), end - at - key.size(), v);
    try {
      sweep_from_json(io::Json::parse(t, "s.json"), "s.json");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(with_cycles("1.17778e+30"), HasSubstr("metrics.planning_cycles must be in [0, 2^53], got 1.17778e+30"));
  EXPECT_THAT(with_cycles("-3"), HasSubstr("metrics.planning_cycles must be in [0, 2^53]"));
  EXPECT_EQ(with_cycles("9007199254740992"), "");
  EXPECT_EQ(with_cycles("120"), "");
}

// Issue #15 "Interrupted work": a stop (SIGINT in the CLI) keeps the finished trials; a run
// cut mid-trial leaves that trial unfinished (no trial.json); resume runs only the rest and
// gives the same trials.json as an uninterrupted run.
TEST(BadInputs, InterruptedTrialsResumeToTheUninterruptedResult) {
  const sim::ScenarioSpec spec = test::small_scenario(1.0, 100);
  test::ScopedTempDir dir;
  sim::TrialOptions whole_opt;
  whole_opt.out_dir = dir / "whole";
  const TrialsRun whole = run_trials_controlled(spec, 4, 1, 7, {}, whole_opt, {});
  ASSERT_FALSE(whole.interrupted);
  ASSERT_EQ(whole.ran, 4);

  // Stop during trial 1 (its 5th cycle): trial 0 is finished, 1 is cut, 2 and 3 never start.
  std::atomic<bool> stop{false};
  int cycles = 0, done = 0;
  sim::TrialOptions opt;
  opt.out_dir = dir / "cut";
  opt.on_cycle = [&](const sim::TrialProgress&) {
    if (done == 1 && ++cycles == 5) stop = true;
  };
  TrialsControl control;
  control.stop = &stop;
  const TrialsRun cut = run_trials_controlled(spec, 4, 1, 7, [&](int d, int) { done = d; }, opt, control);
  EXPECT_TRUE(cut.interrupted);
  EXPECT_EQ(cut.ran, 1);
  EXPECT_EQ(cut.unfinished, (std::vector<int>{1, 2, 3}));
  EXPECT_TRUE(fs::exists(dir / "cut" / "trial_000" / kTrialRecordFile));
  EXPECT_TRUE(fs::exists(dir / "cut" / "trial_001" / "log.jsonl"));  // partial
  EXPECT_FALSE(fs::exists(dir / "cut" / "trial_001" / kTrialRecordFile));

  stop = false;
  control.resume = true;
  opt.on_cycle = {};
  const TrialsRun resumed = run_trials_controlled(spec, 4, 1, 7, {}, opt, control);
  EXPECT_FALSE(resumed.interrupted);
  EXPECT_EQ(resumed.reused, 1);
  EXPECT_EQ(resumed.ran, 3);
  // Every deterministic field equal (wall-clock metrics differ from run to run).
  ASSERT_EQ(resumed.summary.per_trial.size(), 4u);
  EXPECT_EQ(resumed.summary.successes, whole.summary.successes);
  for (std::size_t i = 0; i < 4; ++i) {
    const auto &a = resumed.summary.per_trial[i], &b = whole.summary.per_trial[i];
    EXPECT_EQ(a.index, b.index);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.result.outcome, b.result.outcome);
    for (const auto& f : trial_metric_fields())
      if (f.deterministic) EXPECT_TRUE(test::same_bits(f.get(a), f.get(b))) << f.name << " of trial " << i;
  }

  // Another scenario (more samples): nothing is reused.
  const TrialsRun other = run_trials_controlled(test::small_scenario(1.0, 120), 2, 1, 7, {}, opt, control);
  EXPECT_EQ(other.reused, 0);
  EXPECT_EQ(other.ran, 2);
  EXPECT_FALSE(fs::exists(dir / "cut" / "trial_002"));  // beyond n = 2: removed
}

TEST(BadInputs, ScenarioHashFollowsSettingsAndFiles) {
  const sim::ScenarioSpec a = test::small_scenario(1.0, 100);
  sim::ScenarioSpec b = a;
  EXPECT_EQ(scenario_hash(a), scenario_hash(b));
  b.planner.standard.goal += 1;
  EXPECT_NE(scenario_hash(a), scenario_hash(b));
  b = a;
  b.sim.timeout_s += 1;
  EXPECT_NE(scenario_hash(a), scenario_hash(b));
}
}  // namespace OMNIDWA_UNITY_ID
