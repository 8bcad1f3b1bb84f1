// Issue 15: closed-loop flights under injected faults (scenarios/faults/, faults.hpp) and the
// planner's answers (robustness:, perception.unknown.confirm_frames), on simulated time with
// fixed seeds. Each answer is shown against its paper setting on the same seed.
#include <gtest/gtest.h>

#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa/sim/scenario_runner.hpp"
#include "omnidwa_test_support.hpp"
#include "small_scenario.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

sim::TrialResult fly(const std::string& rel, std::uint64_t seed, const std::vector<std::string>& sets = {}) {
  const auto spec = sim::load_scenario(std::filesystem::path(OMNIDWA_SOURCE_DIR) / rel, sets);
  sim::TrialOptions opt;
  opt.cache_dir = test::temp_dir("faults-cache");
  return sim::run_trial(spec, seed, opt);
}

}  // namespace

TEST(FaultFlights, LatencyCompensationAvoidsTheCollisionsOfA04sLatency) {
  // Issue 15: a fixed latency of 0.4 s collided in 6 of 6 trials of the default scenario.
  const auto paper = fly("scenarios/faults/default_latency_0.4.yaml", 1, {"robustness.latency_compensation=false"});
  EXPECT_EQ(paper.outcome, sim::Outcome::Collision);
  const auto comp = fly("scenarios/faults/default_latency_0.4.yaml", 1);
  EXPECT_EQ(comp.outcome, sim::Outcome::Success);
  EXPECT_EQ(comp.collisions, 0);
}

TEST(FaultFlights, ConfirmationRejectsTheDepthNoisePhantoms) {
  // Depth noise 0.05 m: with one frame per voxel (the paper) phantom voxels in front of the
  // walls block the approach to the goal; two frames reject them.
  // Both flights without the disturbance compensation (the flights this test was written on:
  // its small corrections of the velocity loop's model error change where the phantoms fall,
  // and with it on, this seed's one-frame flight is not blocked).
  const std::uint64_t seed = 1227844342346046657ull;  // trial 0 of `omnidwa trials` (base seed 1)
  const auto paper = fly("scenarios/faults/default_depth_noise_0.05.yaml", seed,
                         {"perception.unknown.confirm_frames=1", "robustness.disturbance.compensation=false"});
  EXPECT_NE(paper.outcome, sim::Outcome::Success);
  EXPECT_EQ(paper.collisions, 0);
  const auto confirm = fly("scenarios/faults/default_depth_noise_0.05.yaml", seed, {"robustness.disturbance.compensation=false"});
  EXPECT_EQ(confirm.outcome, sim::Outcome::Success);
  EXPECT_EQ(confirm.collisions, 0);
}

TEST(FaultFlights, DisturbanceCompensationAvoidsTheGustCollision) {
  // Gusts of 2 m/s: the default scenario collided in 5 of 20 trials (trial 2 at 14.1 s, on a
  // pillar): each gust leaves a velocity offset the planner's rollouts do not have. The
  // compensation (robustness.disturbance) sends the planned command minus the estimated offset.
  const std::uint64_t seed = 2092789425003139053ull;  // trial 2 of `omnidwa trials` (base seed 1)
  const auto paper = fly("scenarios/faults/default_gusts_2.yaml", seed, {"robustness.disturbance.compensation=false"});
  EXPECT_EQ(paper.outcome, sim::Outcome::Collision);
  const auto comp = fly("scenarios/faults/default_gusts_2.yaml", seed, {"robustness.disturbance.compensation=true"});
  EXPECT_EQ(comp.outcome, sim::Outcome::Success);
  EXPECT_EQ(comp.collisions, 0);
}

TEST(FaultFlights, WindMarginAvoidsTheGustOnsetBesideAPillar) {
  // With the compensation alone, trial 16 of base seed 1 met a gust's onset at 18 s beside the
  // pillar near x = 9.3 m: the estimate trailed it by a cycle and the vehicle was pushed into
  // the pillar. It had met three gusts before; the wind margin keeps the room they asked for.
  const std::uint64_t seed = 37284371365065571ull;
  const auto none = fly("scenarios/faults/default_gusts_2.yaml", seed, {"robustness.disturbance.margin_s=0"});
  EXPECT_EQ(none.outcome, sim::Outcome::Collision);
  const auto with = fly("scenarios/faults/default_gusts_2.yaml", seed, {});
  EXPECT_EQ(with.outcome, sim::Outcome::Success);
  EXPECT_EQ(with.collisions, 0);
}

TEST(FaultFlights, ALostRotorIsSurvivedAtTheMaxMarginAttitude) {
  // Rotor 0 lost at 3 s (detected). The fault-tolerant mode (faults.rotor defaults) turns
  // fast and torque first to the max-margin attitude (118.6 deg), the planner plans for it:
  // both scenarios arrive. Round 2's mode (a proportional turn to the 56 deg attitude, torque
  // weight 3) lost ~1 m of height and hit the floor; without telling the planner the start
  // pose is beyond its tilt envelope every cycle and e6 does not arrive.
  const std::uint64_t seed = 1227844342346046657ull;  // trial 0 of `omnidwa trials` (base seed 1)
  const auto def = fly("scenarios/faults/default_rotor_loss.yaml", seed);
  EXPECT_EQ(def.outcome, sim::Outcome::Success);
  EXPECT_EQ(def.collisions, 0);
  const auto round2 = fly("scenarios/faults/default_rotor_loss.yaml", seed,
                          {"faults.rotor.attitude=min_tilt", "faults.rotor.turn_rate_deg_s=0", "faults.rotor.turn_accel_radps2=0",
                           "faults.rotor.turn_rate_gain_per_s=0", "faults.rotor.torque_priority=3",
                           "faults.rotor.hold_while_turning=false", "faults.rotor.planner_reference=false"});
  EXPECT_EQ(round2.outcome, sim::Outcome::Collision);
  const auto e6 = fly("scenarios/faults/e6_offcentre_rotor_loss.yaml", seed);
  EXPECT_EQ(e6.outcome, sim::Outcome::Success);
  EXPECT_EQ(e6.collisions, 0);
  const auto untold = fly("scenarios/faults/e6_offcentre_rotor_loss.yaml", seed, {"faults.rotor.planner_reference=false"});
  EXPECT_NE(untold.outcome, sim::Outcome::Success);
  EXPECT_EQ(untold.collisions, 0);
}

TEST(FaultFlights, OdometryDropoutsNoiseGustsAndSpikesOnAShortFlight) {
  // The small scenario (1.5 m straight) with every odometry fault, gusts and latency spikes
  // at once: it arrives without contact, with brake and continue alike.
  for (const char* loss : {"brake", "continue"}) {
    SCOPED_TRACE(loss);
    sim::ScenarioSpec s = test::small_scenario();
    s.faults.odometry.position_noise_m = 0.02;
    s.faults.odometry.attitude_noise_deg = 1.0;
    s.faults.odometry.velocity_noise_mps = 0.05;
    s.faults.odometry.dropout_probability = 0.2;
    s.faults.odometry.dropout_duration_s = 0.6;
    s.faults.gusts.speed_mps = 2.0;
    s.faults.gusts.rate_hz = 0.5;
    s.faults.latency.spike_probability = 0.2;
    s.faults.latency.spike_s = 0.3;
    s.sim.latency.fixed_s = 0.1;
    s.robustness.odometry_loss = std::string(loss) == "brake" ? OdometryLoss::Brake : OdometryLoss::Continue;
    const auto r = sim::run_trial(s, 3);
    EXPECT_EQ(r.outcome, sim::Outcome::Success);
    EXPECT_EQ(r.collisions, 0);
  }
}

TEST(FaultFlights, SameSeedSameFaultyFlight) {
  sim::ScenarioSpec s = test::small_scenario();
  s.faults.odometry.position_noise_m = 0.02;
  s.faults.odometry.dropout_probability = 0.2;
  s.faults.gusts.speed_mps = 2.0;
  s.faults.latency.spike_probability = 0.2;
  s.faults.latency.spike_s = 0.3;
  sim::TrialOptions opt;
  opt.keep_trajectory = true;
  const auto a = sim::run_trial(s, 8, opt), b = sim::run_trial(s, 8, opt);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) ASSERT_EQ(a.trajectory[i].p_W, b.trajectory[i].p_W) << i;
  const auto c = sim::run_trial(s, 9, opt);
  EXPECT_NE(c.trajectory.back().p_W, a.trajectory.back().p_W);
}
}  // namespace OMNIDWA_UNITY_ID
