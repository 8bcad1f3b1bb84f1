// Stall recovery in the closed loop (issue 14), on simulated time with fixed seeds.
#include <gtest/gtest.h>

#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa/sim/scenario_runner.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

const std::filesystem::path kSrc = OMNIDWA_SOURCE_DIR;

sim::TrialResult fly(const std::string& rel, std::uint64_t seed, const std::vector<std::string>& sets = {},
                     bool keep = false) {
  const auto spec = sim::load_scenario(kSrc / rel, sets);
  sim::TrialOptions opt;
  opt.keep_trajectory = keep;
  return sim::run_trial(spec, seed, opt);
}

int count_events(const sim::TrialResult& r, const std::string& what) {
  int n = 0;
  for (const auto& e : r.events) n += e.what.find(what) != std::string::npos;
  return n;
}

}  // namespace

TEST(StallRecovery, BoxCentredOnThePathStallsWithoutAndDetoursWith) {
  const auto off = fly("scenarios/escape/box_centred.yaml", 21, {"recovery.enabled=false"});
  EXPECT_EQ(off.outcome, sim::Outcome::Stalled);  // the paper's local minimum
  EXPECT_EQ(count_events(off, "detour"), 0);
  // Why it stopped (issue 17): the box ahead, which is in the static map, where it stood.
  ASSERT_TRUE(off.has_stop);
  EXPECT_EQ(off.stop.blocked_by, BlockedBy::StaticMap);
  EXPECT_GT(off.stop.rejected_static, 0u);
  EXPECT_EQ(sim::summary_json(off).get("stop").get_string("blocked_by"), "static_map");
  EXPECT_LT(off.stop.p_W.x(), 5.0);
  const auto on = fly("scenarios/escape/box_centred.yaml", 21);
  EXPECT_EQ(on.outcome, sim::Outcome::Success);
  EXPECT_EQ(on.collisions, 0);
  EXPECT_GE(count_events(on, "follow_path -> follow_path: detour: stalled at s="), 1);
}

TEST(StallRecovery, ClosedRoomEndsBlockedNotTimeout) {
  const auto r = fly("scenarios/escape/closed_room.yaml", 28);
  EXPECT_EQ(r.outcome, sim::Outcome::Blocked);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GE(count_events(r, "-> stalled: blocked: no way past s="), 1);
  EXPECT_GE(count_events(r, "attempt 3: "), 1);  // every attempt was made
  ASSERT_TRUE(r.has_stop);
  EXPECT_EQ(r.stop.blocked_by, BlockedBy::StaticMap);  // the walls are in the map
}

TEST(StallRecovery, FreeFlightIsUnchangedWithRecoveryOn) {
  // The default flight never stalls: with recovery on it is the same flight, bit for bit.
  const auto off = fly("scenarios/default.yaml", 1, {}, true);
  const auto on = fly("scenarios/default.yaml", 1, {"recovery.enabled=true"}, true);
  EXPECT_EQ(off.outcome, sim::Outcome::Success);
  EXPECT_EQ(on.outcome, off.outcome);
  ASSERT_EQ(on.trajectory.size(), off.trajectory.size());
  for (std::size_t i = 0; i < on.trajectory.size(); ++i) {
    ASSERT_EQ(on.trajectory[i].p_W, off.trajectory[i].p_W) << i;
    ASSERT_EQ(on.trajectory[i].q_W_B.coeffs(), off.trajectory[i].q_W_B.coeffs()) << i;
  }
  EXPECT_EQ(count_events(on, "detour"), 0);
}
}  // namespace OMNIDWA_UNITY_ID
