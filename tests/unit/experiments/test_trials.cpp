// Monte-Carlo trials (omnidwa/experiments/trials.hpp): seeds, randomisation, parallel
// runs identical for every thread count, the summary and its JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "omnidwa/experiments/trials.hpp"
#include "omnidwa_test_support.hpp"
#include "small_scenario.hpp"

using namespace omnidwa;
using namespace omnidwa::sim;
using namespace omnidwa::experiments;
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {

TEST(Trials, SeedsAreSplitmix64OfBasePlusIndex) {
  EXPECT_EQ(splitmix64(0), 0xe220a8397b1dcdafULL);  // first output of splitmix64 from state 0
  EXPECT_EQ(trial_seed(0, 0), 0xe220a8397b1dcdafULL & 0x7fffffffffffffffULL);
  EXPECT_EQ(trial_seed(5, 3), trial_seed(8, 0));  // a function of base + index only
  std::set<std::uint64_t> seen;
  for (int i = 0; i < 1000; ++i) {
    const auto s = trial_seed(42, i);
    EXPECT_EQ(s, trial_seed(42, i));
    EXPECT_LT(s, 1ULL << 63);
    seen.insert(s);
  }
  EXPECT_EQ(seen.size(), 1000u);
  EXPECT_NE(trial_seed(1, 0), trial_seed(2, 0));
}

TEST(Trials, ZeroRandomizationLeavesTheScenarioUnchanged) {
  ScenarioSpec s = test::small_scenario();
  s.world.unknown_boxes.push_back({Vec3(1, 2, 3), Vec3::Ones(), Quat::Identity()});
  const ScenarioSpec r = randomized(s, 7);
  EXPECT_FALSE(r.start.has_value());
  EXPECT_EQ(r.world.unknown_boxes[0].center_W, Vec3(1, 2, 3));
}

TEST(Trials, RandomizationStaysInsideItsBoundsAndIsDeterministic) {
  ScenarioSpec s = test::small_scenario();
  const Quat q0(Eigen::AngleAxisd(0.3, Vec3::UnitX()));  // a rolled start: yaw must be about WORLD z
  s.start = Pose{Vec3(0, 0, 1.5), q0};
  s.world.unknown_boxes.push_back({Vec3(1, 0, 1.5), Vec3::Constant(0.5), Quat::Identity()});
  MovingObstacleSpec m;
  m.p0_W = Vec3(3, 1, 1.5);
  s.world.moving.push_back(m);
  s.randomization.start_position_m = Vec3(0.2, 0.1, 0.0);
  s.randomization.start_yaw_deg = 10;
  s.randomization.obstacle_position_m = Vec3(0.3, 0.3, 0.05);
  bool any_differs = false;
  for (int i = 0; i < 200; ++i) {
    const std::uint64_t seed = trial_seed(3, i);
    const ScenarioSpec r = randomized(s, seed);
    ASSERT_TRUE(r.start.has_value());
    const Vec3 dp = r.start->p_W - s.start->p_W;
    EXPECT_LE(std::abs(dp.x()), 0.2);
    EXPECT_LE(std::abs(dp.y()), 0.1);
    EXPECT_EQ(dp.z(), 0.0);
    // q = Rz(dyaw) q0: q q0^-1 is a rotation about world z by at most 10 deg.
    const Eigen::AngleAxisd rel(r.start->q_W_B * q0.conjugate());
    if (rel.angle() > 1e-12) {
      EXPECT_NEAR(std::abs(rel.axis().z()), 1.0, 1e-9);
    }
    EXPECT_LE(rel.angle(), 10.0 * M_PI / 180.0 + 1e-12);
    const Vec3 db = r.world.unknown_boxes[0].center_W - s.world.unknown_boxes[0].center_W;
    const Vec3 dm = r.world.moving[0].p0_W - s.world.moving[0].p0_W;
    EXPECT_TRUE((db.array().abs() <= Vec3(0.3, 0.3, 0.05).array()).all());
    EXPECT_TRUE((dm.array().abs() <= Vec3(0.3, 0.3, 0.05).array()).all());
    any_differs = any_differs || (db - dm).norm() > 1e-9;
    // The same seed gives the same scenario.
    const ScenarioSpec again = randomized(s, seed);
    EXPECT_EQ(again.start->p_W, r.start->p_W);
    EXPECT_EQ(again.world.unknown_boxes[0].center_W, r.world.unknown_boxes[0].center_W);
  }
  EXPECT_TRUE(any_differs);
  EXPECT_NE(randomized(s, 1).start->p_W, randomized(s, 2).start->p_W);
  // Turning the obstacle jitter off does not change the start draws (fixed draw order).
  ScenarioSpec no_obst = s;
  no_obst.randomization.obstacle_position_m = Vec3::Zero();
  EXPECT_EQ(randomized(no_obst, 11).start->p_W, randomized(s, 11).start->p_W);
  EXPECT_EQ(randomized(no_obst, 11).world.unknown_boxes[0].center_W, s.world.unknown_boxes[0].center_W);
}

TEST(Trials, SummaryStatisticsAndJson) {
  std::vector<TrialRecord> recs(3);
  const double ct[3] = {0.1, 0.3, 0.2};
  const Outcome out[3] = {Outcome::Success, Outcome::Collision, Outcome::Success};
  for (int i = 0; i < 3; ++i) {
    recs[i].index = 2 - i;  // out of order on purpose
    recs[i].seed = 100 + i;
    recs[i].result.outcome = out[i];
    recs[i].result.metrics.cross_track_mean_m = ct[i];
    recs[i].path_length_m = 10;
    recs[i].progress_m = 5;
  }
  const TrialsSummary s = summarize_trials(recs, "x", 9);
  EXPECT_EQ(s.trials, 3);
  EXPECT_EQ(s.successes, 2);
  EXPECT_DOUBLE_EQ(s.success_rate, 2.0 / 3.0);
  EXPECT_EQ(s.outcome_count(Outcome::Collision), 1);
  EXPECT_EQ(s.per_trial[0].index, 0);
  EXPECT_NEAR(s.metric("cross_track_mean_m").mean, 0.2, 1e-12);
  EXPECT_NEAR(s.metric("cross_track_mean_m").median, 0.2, 1e-12);
  EXPECT_NEAR(s.metric("cross_track_mean_m").p95, 0.29, 1e-12);
  EXPECT_NEAR(s.metric("progress_ratio").mean, (1.0 + 0.5 + 1.0) / 3.0, 1e-12);  // success counts as 1
  const Interval w = wilson_interval(2, 3);
  EXPECT_EQ(s.wilson_low, w.low);
  EXPECT_THROW(s.metric("nope"), std::out_of_range);
  for (const auto& f : trial_metric_fields()) EXPECT_NO_THROW(s.metric(f.name));

  const io::Json j = io::Json::parse(trials_json(s).dump(), "trials.json");
  for (const char* k : {"trials", "successes", "success_rate", "wilson_low", "wilson_high", "outcomes.success",
                        "outcomes.collision", "outcomes.timeout", "outcomes.stalled", "metrics.cross_track_mean_m.mean",
                        "metrics.heading_error_mean_deg.median", "metrics.lookahead_error_mean_deg.p95", "per_trial"})
    EXPECT_TRUE(j.has(k)) << k;
  EXPECT_EQ(j.get_int("outcomes.success"), 2);
  EXPECT_EQ(j.get("per_trial").size(), 3u);
  // Round trip of a record, bit for bit.
  const TrialRecord back = trial_record_from_json(j.get("per_trial").at(1));
  EXPECT_EQ(back.index, 1);
  EXPECT_EQ(back.seed, s.per_trial[1].seed);
  EXPECT_EQ(back.result.outcome, Outcome::Collision);
  EXPECT_EQ(back.result.metrics.cross_track_mean_m, 0.3);
  EXPECT_EQ(back.progress_ratio(), 0.5);
  EXPECT_THROW(outcome_from_string("exploded"), std::invalid_argument);
}

TEST(Trials, ParallelTrialsAreIdenticalForOneAndTwoThreads) {
  ScenarioSpec s = test::small_scenario();
  s.randomization.start_position_m = Vec3(0.05, 0.05, 0.05);
  s.randomization.start_yaw_deg = 5;
  const auto dir = test::temp_dir("trials");
  TrialOptions opt;
  opt.out_dir = dir / "j2";
  int calls = 0, last_done = 0, last_n = 0;
  const TrialsSummary a = run_trials(s, 3, 1, 77, {}, {});
  const TrialsSummary b = run_trials(s, 3, 2, 77, [&](int done, int n) { ++calls, last_done = done, last_n = n; }, opt);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(last_n, 3);
  EXPECT_EQ(last_done, 3);
  ASSERT_EQ(a.per_trial.size(), 3u);
  ASSERT_EQ(b.per_trial.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const TrialRecord &x = a.per_trial[i], &y = b.per_trial[i];
    EXPECT_EQ(x.index, i);
    EXPECT_EQ(x.seed, trial_seed(77, i));
    EXPECT_EQ(x.seed, y.seed);
    EXPECT_EQ(x.result.outcome, y.result.outcome);
    EXPECT_EQ(x.progress_m, y.progress_m);
    for (const auto& f : trial_metric_fields())
      if (f.deterministic) {
        EXPECT_EQ(f.get(x), f.get(y)) << f.name << " of trial " << i;
      }
    EXPECT_TRUE(std::filesystem::exists(dir / "j2" / trial_dir_name(i) / "log.jsonl"));
    EXPECT_TRUE(std::filesystem::exists(dir / "j2" / trial_dir_name(i) / "summary.json"));
    EXPECT_TRUE(std::filesystem::exists(dir / "j2" / trial_dir_name(i) / "scenario.json"));
  }
  // The trials differ (randomised starts), and the short path is flown successfully.
  EXPECT_NE(a.per_trial[0].result.metrics.distance_m, a.per_trial[1].result.metrics.distance_m);
  EXPECT_EQ(a.successes, 3);
  EXPECT_EQ(a.success_rate, b.success_rate);
  EXPECT_THROW(run_trials(s, 0, 1, 1), std::invalid_argument);
  EXPECT_THROW(run_trials(s, 1, 0, 1), std::invalid_argument);
  std::filesystem::remove_all(dir);
}
}  // namespace OMNIDWA_UNITY_ID
