// Weight-tuning sweeps (omnidwa/experiments/sweep.hpp): grid parsing and its errors, the
// enumeration order, shards, the ranking and top-2 % relative weights, and shard + merge
// reproducing the unsharded run exactly.
#include <gtest/gtest.h>

#include "omnidwa/experiments/sweep.hpp"
#include "small_scenario.hpp"

using namespace omnidwa;
using namespace omnidwa::sim;
using namespace omnidwa::experiments;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

//! The message of the std::invalid_argument that parse_weight_grid(text) throws.
std::string grid_error(const std::string& text) {
  try {
    parse_weight_grid(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(Sweep, GridParsing) {
  const WeightGrid g = parse_weight_grid("goal=10:50:10,head=0:40:10");
  ASSERT_EQ(g.axes.size(), 2u);
  EXPECT_EQ(g.axes[0].key, "goal");
  EXPECT_EQ(g.axes[0].values, (std::vector<double>{10, 20, 30, 40, 50}));
  EXPECT_EQ(g.axes[1].key, "head");
  EXPECT_EQ(g.axes[1].values, (std::vector<double>{0, 10, 20, 30, 40}));
  EXPECT_EQ(g.product_size(), 25u);
  // Canonical order and text whatever the input order; spaces ignored.
  const WeightGrid h = parse_weight_grid(" head=0:40:10 , goal=10:50:10 ");
  EXPECT_EQ(h.text, "goal=10:50:10,head=0:40:10");
  EXPECT_EQ(h.text, g.text);
  // A single value; fractional steps without accumulated rounding; stop off the grid.
  EXPECT_EQ(parse_weight_grid("look=5").axes[0].values, std::vector<double>{5});
  const auto frac = parse_weight_grid("path=0:1:0.1").axes[0].values;
  ASSERT_EQ(frac.size(), 11u);
  EXPECT_EQ(frac[3], 0.3);
  EXPECT_EQ(frac[10], 1.0);
  EXPECT_EQ(parse_weight_grid("goal=0:10:3").axes[0].values, (std::vector<double>{0, 3, 6, 9}));
  // Agile weights after the Standard ones.
  const WeightGrid a = parse_weight_grid("agile.clear=1:5:2,goal=40");
  EXPECT_EQ(a.axes[0].key, "goal");
  EXPECT_EQ(a.axes[1].key, "agile.clear");
  EXPECT_EQ(parse_weight_grid("standard.head=3").axes[0].key, "head");
}

TEST(Sweep, GridErrorsNameTheBadToken) {
  EXPECT_NE(grid_error("goal").find("'goal'"), std::string::npos);
  EXPECT_NE(grid_error("goal=10,foo=1").find("'foo=1'"), std::string::npos);
  EXPECT_NE(grid_error("goal=10,foo=1").find("unknown weight 'foo'"), std::string::npos);
  EXPECT_NE(grid_error("goal=1:x:2").find("'goal=1:x:2'"), std::string::npos);
  EXPECT_NE(grid_error("goal=1:x:2").find("'x' is not a finite number"), std::string::npos);
  EXPECT_NE(grid_error("head=10:5:1").find("stop < start"), std::string::npos);
  EXPECT_NE(grid_error("head=1:2:0").find("'head=1:2:0': step must be > 0"), std::string::npos);
  EXPECT_NE(grid_error("look=-1").find("'look=-1': weights must be >= 0"), std::string::npos);
  EXPECT_NE(grid_error("goal=1,goal=2").find("given twice"), std::string::npos);
  EXPECT_NE(grid_error("goal=1,,head=2").find("empty token"), std::string::npos);
  EXPECT_NE(grid_error("goal=1:2").find("'goal=1:2'"), std::string::npos);
  EXPECT_NE(grid_error("goal=nan").find("not a finite number"), std::string::npos);
  EXPECT_NE(grid_error("goal=0:1:0.00001").find("more than"), std::string::npos);
  EXPECT_NE(grid_error("").find("empty"), std::string::npos);
}

TEST(Sweep, EnumerationOrderAndShards) {
  PlannerConfig base;
  base.standard = {40, 20, 30, 10, 0, 0};
  const auto c = enumerate_grid(parse_weight_grid("head=0:1:1,goal=1:2:1"), base);
  ASSERT_EQ(c.size(), 4u);
  // Row-major over (goal, head): the last axis varies fastest.
  const double expect[4][2] = {{1, 0}, {1, 1}, {2, 0}, {2, 1}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(c[i].index, i);
    EXPECT_EQ(c[i].standard.goal, expect[i][0]);
    EXPECT_EQ(c[i].standard.head, expect[i][1]);
    EXPECT_EQ(c[i].standard.path, 20);  // not on an axis: the base value
    EXPECT_EQ(c[i].values, (std::vector<double>{expect[i][0], expect[i][1]}));
  }
  // All-zero Standard weights are dropped and the rest renumbered.
  const auto z = enumerate_grid(parse_weight_grid("goal=0:1:1,path=0,head=0,look=0"), base);
  ASSERT_EQ(z.size(), 1u);
  EXPECT_EQ(z[0].index, 0);
  EXPECT_EQ(z[0].standard.goal, 1);

  const Shard s = parse_shard("2/3");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 3);
  EXPECT_TRUE(s.contains(1));
  EXPECT_TRUE(s.contains(4));
  EXPECT_FALSE(s.contains(0));
  EXPECT_FALSE(s.contains(2));
  for (const char* bad : {"0/3", "4/3", "a/b", "3", "1/0", "-1/2", ""}) EXPECT_THROW(parse_shard(bad), std::invalid_argument) << bad;
}

TEST(Sweep, RankingAndTopRelativeWeightsHandComputed) {
  SweepResult r;
  r.axes = {"goal"};
  r.total_configs = 3;
  r.top_fraction = 0.02;
  const double ct[3] = {0.3, 0.1, 0.2};  // config 1 is best, then 2, then 0
  const CostWeights w[3] = {{10, 10, 10, 10, 0, 0}, {40, 20, 30, 10, 0, 0}, {30, 30, 30, 10, 0, 0}};
  for (int i = 0; i < 3; ++i) {
    ConfigResult c;
    c.config.index = i;
    c.config.standard = w[i];
    c.config.values = {w[i].goal};
    TrialRecord t;
    t.result.outcome = Outcome::Success;
    t.result.metrics.cross_track_mean_m = ct[i];
    c.trials = {t, t};
    r.configs.push_back(c);
  }
  rank_sweep(r, {GradingWeights::baseline()});
  ASSERT_EQ(r.rankings.size(), 1u);
  const SweepRanking& k = r.rankings[0];
  EXPECT_EQ(k.order, (std::vector<int>{1, 2, 0}));
  EXPECT_NEAR(k.grades[1], 0.25 * 0.1 / 0.1, 1e-12);
  EXPECT_EQ(k.top_count, 1);  // max(1, floor(0.02 * 3))
  EXPECT_NEAR(k.top_relative_standard_pct[0], 40.0, 1e-12);
  EXPECT_NEAR(k.top_relative_standard_pct[2], 30.0, 1e-12);
  // Top 2 of 3: mean of (40, 20, 30, 10) % and (30, 30, 30, 10) / 100 %.
  r.top_fraction = 0.67;
  rank_sweep(r, {GradingWeights::baseline()});
  EXPECT_EQ(r.rankings[0].top_count, 2);
  EXPECT_NEAR(r.rankings[0].top_relative_standard_pct[0], 35.0, 1e-12);
  EXPECT_NEAR(r.rankings[0].top_relative_standard_pct[1], 25.0, 1e-12);
  EXPECT_NEAR(r.rankings[0].top_relative_standard_pct[3], 10.0, 1e-12);
}

TEST(Sweep, ShardsMergeToExactlyTheUnshardedResult) {
  const ScenarioSpec spec = test::small_scenario(1.0, 100);
  SweepOptions o;
  o.grid = parse_weight_grid("goal=20:40:20,head=10:30:20");
  o.trials_per_config = 1;
  o.jobs = 2;
  o.base_seed = 5;
  const SweepResult whole = run_sweep(spec, o);
  ASSERT_TRUE(whole.complete());
  ASSERT_EQ(whole.configs.size(), 4u);

  std::vector<SweepResult> shards;
  std::vector<std::string> names;
  for (int k = 1; k <= 2; ++k) {
    SweepOptions so = o;
    so.shard = {k, 2};
    so.jobs = k;  // different thread counts per shard
    const SweepResult part = run_sweep(spec, so);
    EXPECT_FALSE(part.complete());
    EXPECT_EQ(part.configs.size(), 2u);
    for (const auto& c : part.configs) EXPECT_EQ(c.config.index % 2, k - 1);
    // Through the file format, as `omnidwa merge` reads it.
    names.push_back("shard" + std::to_string(k) + ".json");
    shards.push_back(sweep_from_json(io::Json::parse(sweep_json(part).dump(1), names.back()), names.back()));
  }
  const SweepResult merged = merge_sweeps(shards, names);
  ASSERT_TRUE(merged.complete());
  EXPECT_EQ(merged.shard.count, 1);
  ASSERT_EQ(merged.rankings.size(), whole.rankings.size());
  for (std::size_t g = 0; g < whole.rankings.size(); ++g) {
    const auto &a = whole.rankings[g], &b = merged.rankings[g];
    EXPECT_EQ(a.grading.name, b.grading.name);
    EXPECT_EQ(a.order, b.order);
    EXPECT_EQ(a.grades, b.grades);
    EXPECT_EQ(a.top_count, b.top_count);
    EXPECT_EQ(a.top_relative_standard_pct, b.top_relative_standard_pct);
    EXPECT_EQ(a.top_relative_agile_pct, b.top_relative_agile_pct);
  }
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(merged.configs[i].config.index, static_cast<int>(i));
    EXPECT_EQ(merged.configs[i].config.values, whole.configs[i].config.values);
    EXPECT_EQ(merged.configs[i].trials[0].result.metrics.cross_track_mean_m,
              whole.configs[i].trials[0].result.metrics.cross_track_mean_m);
  }
  // The unsharded result also survives its own file format unchanged.
  const SweepResult again = sweep_from_json(io::Json::parse(sweep_json(whole).dump(), "whole.json"), "whole.json");
  EXPECT_EQ(again.rankings[0].order, whole.rankings[0].order);
  EXPECT_EQ(again.rankings[0].top_relative_standard_pct, whole.rankings[0].top_relative_standard_pct);

  // Merge errors: a missing shard, a shard twice, a different sweep.
  try {
    merge_sweeps({shards[0]}, {names[0]});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing shard(s): 2/2"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(merge_sweeps({shards[0]}, {names[0]}, true));
  EXPECT_THROW(merge_sweeps({shards[0], shards[0]}, {names[0], names[0]}), std::runtime_error);
  SweepResult other = shards[1];
  other.grid = "goal=1";
  try {
    merge_sweeps({shards[0], other}, names);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("shard2.json: grid"), std::string::npos) << e.what();
  }
  EXPECT_THROW(sweep_from_json(io::Json::parse("{\"format\": \"x\"}", "x.json"), "x.json"), std::runtime_error);
}
}  // namespace OMNIDWA_UNITY_ID
