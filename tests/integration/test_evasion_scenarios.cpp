// Issue 6 scenarios (c), (d), (e) in closed loop, on simulated time, >= 20 seeds each with the
// scenario's per-trial randomisation: success, zero ground-truth collisions, an evasion that
// pre-empts path following and hands control back to the 6D-DWA.
#include <gtest/gtest.h>

#include <fstream>

#include "omnidwa/io/json.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa/sim/scenario_runner.hpp"
#include "omnidwa/experiments/trials.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

constexpr int kSeeds = 20;

struct Flown {
  sim::TrialResult result;
  std::filesystem::path dir;
};

Flown fly(const sim::ScenarioSpec& base, int i) {
  const std::uint64_t seed = experiments::trial_seed(base.seed, i);
  const sim::ScenarioSpec spec = experiments::randomized(base, seed);
  sim::TrialOptions opt;
  opt.out_dir = test::temp_dir("evasion");
  return {sim::run_trial(spec, seed, opt), opt.out_dir};
}

bool has_event(const sim::TrialResult& r, const std::string& what) {
  for (const auto& e : r.events)
    if (e.what.find(what) != std::string::npos) return true;
  return false;
}

void expect_evade_and_resume(const sim::TrialResult& r, int i) {
  EXPECT_EQ(r.outcome, sim::Outcome::Success) << "trial " << i;
  EXPECT_EQ(r.collisions, 0) << "trial " << i;
  EXPECT_TRUE(has_event(r, "follow_path -> evade")) << "trial " << i;
  EXPECT_TRUE(has_event(r, "evade -> follow_path")) << "trial " << i;  // control returns to the DWA
  EXPECT_TRUE(has_event(r, "follow_path -> goal_reached")) << "trial " << i;  // ... which resumes the path
}

sim::ScenarioSpec load(const char* rel) { return sim::load_scenario(std::filesystem::path(OMNIDWA_SOURCE_DIR) / rel); }

}  // namespace

TEST(EvasionScenarios, C_FirstCandidateBlockedByStaticWall) {
  const auto base = load("scenarios/paper/e7_evasion_static.yaml");
  for (int i = 0; i < kSeeds; ++i) {
    const Flown f = fly(base, i);
    expect_evade_and_resume(f.result, i);
    // The log's first evasion record: candidate 0 (e_opt, towards the wall) was rejected by
    // the static check and a later candidate was chosen.
    std::ifstream in(f.dir / "log.jsonl");
    std::string line;
    bool seen = false;
    while (std::getline(in, line) && !seen) {
      const io::Json j = io::Json::parse(line, "log.jsonl");
      if (!j.has("evasion.candidates") || j.get_int("evasion.chosen") < 0) continue;
      seen = true;
      const io::Json c = j.get("evasion.candidates");
      ASSERT_GE(c.size(), 2u);
      EXPECT_EQ(c.at(0).dump().find("\"collision_free\":false") != std::string::npos, true) << "trial " << i;
      EXPECT_GT(j.get_int("evasion.chosen"), 0) << "trial " << i;
    }
    EXPECT_TRUE(seen) << "trial " << i;
  }
}

TEST(EvasionScenarios, D_ThreatDuringPathFollowingThenResume) {
  const auto base = load("scenarios/paper/e7_evasion_path.yaml");
  for (int i = 0; i < kSeeds; ++i) expect_evade_and_resume(fly(base, i).result, i);
}

TEST(EvasionScenarios, E_MovingObstacleSeenOnlyByTheCamera) {
  const auto base = load("scenarios/paper/e8_tracked_threat.yaml");
  ASSERT_EQ(base.threats.source, sim::ThreatSpec::Tracker);  // no artificial messages
  for (int i = 0; i < kSeeds; ++i) expect_evade_and_resume(fly(base, i).result, i);
}

// Scenarios (a) and (b), paper III-E, as multi-trial runs with per-trial randomisation (start
// position and yaw, obstacle placement). Measured on 20 trials (seeds 0..19 from the
// scenario's seed): off-centre 20/20 (Wilson 95 % [0.84, 1.00]), centred 19/20 ([0.76, 0.99]).
// Floors: off-centre >= 0.70 and centred >= 0.40, the paper's own figures rounded down
// (72.2 % and 41.4 %): a regression below the paper's level fails, while our measured
// intervals lie well above the floors, so seed-to-seed noise does not.
TEST(AgileScenarios, OffCentreAndCentredSuccessRates) {
  for (const auto& [file, floor] : {std::pair{"scenarios/paper/e6_offcentre.yaml", 0.70}, std::pair{"scenarios/paper/e6_centred.yaml", 0.40}}) {
    const auto spec = load(file);
    ASSERT_TRUE(spec.perception.camera);
    const experiments::TrialsSummary s = experiments::run_trials(spec, 20, 1, spec.seed, {}, {});
    RecordProperty(std::string(file) + ":success_rate", std::to_string(s.success_rate));
    EXPECT_GE(s.success_rate, floor) << file;
    EXPECT_EQ(s.trials, 20);
  }
}
}  // namespace OMNIDWA_UNITY_ID
