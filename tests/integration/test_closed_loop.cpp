// Closed-loop integration tests on simulated time with fixed seeds (issue: simulator and
// main job). They assert outcomes and the paper's path-following figures, never wall time.
#include <gtest/gtest.h>

#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa/sim/scenario_runner.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

sim::TrialResult fly(const std::string& rel, std::uint64_t seed) {
  const auto spec = sim::load_scenario(std::filesystem::path(OMNIDWA_SOURCE_DIR) / rel);
  sim::TrialOptions opt;
  opt.out_dir = test::temp_dir("closed-loop");
  opt.cache_dir = opt.out_dir / "cache";
  auto r = sim::run_trial(spec, seed, opt);
  EXPECT_TRUE(std::filesystem::exists(opt.out_dir / "log.jsonl"));
  EXPECT_TRUE(std::filesystem::exists(opt.out_dir / "summary.json"));
  return r;
}

void expect_paper_path_following(const sim::TrialResult& r) {
  EXPECT_EQ(r.outcome, sim::Outcome::Success);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LT(r.metrics.cross_track_mean_m, 0.1);       // paper: < 0.1 m
  EXPECT_LE(r.metrics.heading_error_mean_deg, 13.0);  // paper: ~13 deg
  EXPECT_LE(r.metrics.lookahead_error_mean_deg, 10.0);  // paper: ~10 deg
  EXPECT_GT(r.metrics.min_clearance_m, 0.0);
}

}  // namespace

TEST(ClosedLoop, DefaultScenarioDetoursAroundPillarsAndFollowsThePath) {
  const auto r = fly("scenarios/default.yaml", 1);
  expect_paper_path_following(r);
  // The pillars force a detour: the path passes 0.39-0.44 m from their faces, less than the
  // 0.61 m the inflated rotor spheres reach, so the vehicle must leave the path by more than
  // 0.1 m somewhere.
  EXPECT_GT(r.metrics.cross_track_max_m, 0.1);
}

TEST(ClosedLoop, DenseWaypointPathInAnEmptyWorld) {
  for (std::uint64_t seed : {4u, 5u}) expect_paper_path_following(fly("scenarios/paper/e4_dense_path.yaml", seed));
}

TEST(ClosedLoop, SameSeedSameTrajectory) {
  const auto spec = sim::load_scenario(std::filesystem::path(OMNIDWA_SOURCE_DIR) / "scenarios/paper/e4_dense_path.yaml");
  sim::TrialOptions opt;
  opt.keep_trajectory = true;
  const auto a = sim::run_trial(spec, 9, opt), b = sim::run_trial(spec, 9, opt);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) EXPECT_EQ(a.trajectory[i].p_W, b.trajectory[i].p_W);
}
}  // namespace OMNIDWA_UNITY_ID
