// Bad scenario inputs (docs/reliability.md, issue #15): values that used to overflow later and
// give a silently wrong trial are refused where they enter, naming the key, the range and the
// value; output names cannot leave results/; a mesh listed many times is read once.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "omnidwa/io/yaml_util.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;
using ::testing::HasSubstr;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

const std::string kVehicle = std::string(OMNIDWA_SOURCE_DIR) + "/vehicles/omnicopter.yaml";

std::string base_text(const std::string& name = "t") {
  return "name: " + name + "\nvehicle: " + kVehicle + "\npath:\n  waypoints:\n    - {position: [0, 0, 1.5]}\n    - {position: [2, 0, 1.5]}\n";
}

// The error for the base scenario with one --set override ("" when it is accepted).
std::string error_with(const std::vector<std::string>& sets, const std::string& name = "t") {
  try {
    sim::parse_scenario_yaml(base_text(name), "bad.yaml", ".", sets);
  } catch (const io::ConfigError& e) {
    return e.what();
  }
  return "";
}
std::string error_with(const std::string& set, const std::string& name = "t") {
  return error_with(std::vector<std::string>{set}, name);
}

}  // namespace

// Issue #15, silent result 2: each of these was accepted and overflowed later.
TEST(BadInputs, OverflowingNumbersAreOutOfRange) {
  EXPECT_THAT(error_with("simulation.timeout_s=1e16"), HasSubstr("simulation.timeout_s must be in (0, 1e+05], got 1e+16"));
  EXPECT_THAT(error_with("simulation.latency.fixed_s=1e300"), HasSubstr("simulation.latency.fixed_s must be in [0, 10], got 1e+300"));
  EXPECT_THAT(error_with("perception.camera_params.rate_hz=1e-30"),
              HasSubstr("perception.camera_params.rate_hz must be in [0.1, 1000], got 1e-30"));
  EXPECT_THAT(error_with("map.voxel_size_m=1e-300"), HasSubstr("map.voxel_size_m must be in [0.001, 10], got 1e-300"));
  EXPECT_THAT(error_with("map.voxel_origin=[1e300, 0, 0]"),
              HasSubstr("map.voxel_origin must have every component in [-1e+06, 1e+06], got (1e+300, 0, 0)"));
  EXPECT_THAT(error_with("planner.period_s=1e6"), HasSubstr("planner.period_s must be in [0.001, 1], got 1e+06"));
  EXPECT_THAT(error_with("planner.sampler.samples=10000000"),
              HasSubstr("planner.sampler.samples must be in [1, 1000000], got 10000000"));
  EXPECT_THAT(error_with(std::vector<std::string>{"planner.sampler.samples=1000000", "planner.poses_per_rollout=20"}),
              HasSubstr("planner.sampler.samples x planner.poses_per_rollout = 2e+07 rollout poses, more than the budget of 1e+07"));
  // The values the ranges still allow load.
  EXPECT_EQ(error_with("simulation.timeout_s=3600"), "");
  EXPECT_EQ(error_with("planner.sampler.samples=100000"), "");  // 1e6 poses
  EXPECT_EQ(error_with("map.voxel_origin=[0.05, -0.05, 0]"), "");
}

// Issue #15, silent result 5: a negative seed in YAML wrapped to 18446744073709551611.
TEST(BadInputs, NegativeSeedIsRefused) {
  EXPECT_THAT(error_with("seed=-5"), HasSubstr("seed must be >= 0, got -5"));
  const auto s = sim::parse_scenario_yaml(base_text(), "ok.yaml", ".", {"seed=5"});
  EXPECT_EQ(s.seed, 5u);
}

TEST(BadInputs, AllZeroWeightsAreRefused) {
  EXPECT_THAT(error_with("planner.weights.standard={goal: 0, path: 0, head: 0, look: 0, clear: 0, face: 0}"),
              HasSubstr("planner.weights.standard: every weight is 0"));
}

// Issue #15, silent result 3: the name makes the default output folder results/run/NAME.
TEST(BadInputs, ScenarioNameCannotLeaveResults) {
  EXPECT_THAT(error_with("seed=1", "../../../x"), HasSubstr("name must not start with '.'"));
  EXPECT_THAT(error_with("name=/tmp/x"), HasSubstr("name must be a plain name without path separators"));
  EXPECT_THAT(error_with("name=a/../../b"), HasSubstr("without path separators"));
  EXPECT_THAT(error_with("name=\"a b\""), HasSubstr("may only hold letters, digits"));
  EXPECT_EQ(error_with("name=e6_centred-wc1.v2"), "");
}

// Unbounded work: the same mesh listed 1001 times was densified 1001 times (minutes, GBs).
TEST(BadInputs, AMeshListedManyTimesIsReadOnce) {
  std::string list;
  const std::string mesh = std::string(OMNIDWA_SOURCE_DIR) + "/scenarios/worlds/wall.stl";
  for (int i = 0; i < 1001; ++i) list += (i ? ", " : "") + (i % 2 ? mesh : std::string(OMNIDWA_SOURCE_DIR) + "/scenarios/../scenarios/worlds/wall.stl");
  const auto s = sim::parse_scenario_yaml(base_text() + "world:\n  known_meshes: [" + list + "]\n", "dup.yaml", ".");
  ASSERT_EQ(s.world.known_meshes.size(), 1u);
}
}  // namespace OMNIDWA_UNITY_ID
