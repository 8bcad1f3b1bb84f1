// Scenario profiles (sim/profiles.hpp): `profile: NAME` / `--profile NAME` fills in the settings
// a scenario does not give; the file and --set win; an unknown name is an error naming it.
#include <gtest/gtest.h>

#include <algorithm>
#include <gmock/gmock.h>

#include <fstream>

#include "omnidwa/io/yaml_util.hpp"
#include "omnidwa/sim/profiles.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;
using ::testing::HasSubstr;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

const std::string kVehicle = std::string(OMNIDWA_SOURCE_DIR) + "/vehicles/omnicopter.yaml";

std::string base_text() {
  return "name: t\nvehicle: " + kVehicle +
         "\npath:\n  waypoints:\n    - {position: [0, 0, 1.5]}\n    - {position: [2, 0, 1.5]}\n";
}

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    sim::parse_scenario_yaml(text, "bad.yaml", ".", sets);
  } catch (const io::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ScenarioProfiles, DefaultsAreTheSafetyOptionsOn) {
  const auto s = sim::parse_scenario_yaml(base_text(), "t.yaml", ".");
  EXPECT_EQ(s.profile, "");
  EXPECT_EQ(s.perception.unknown.memory, ObstacleMemory::Raycast);
  EXPECT_NEAR(s.planner.tilt_max_standard_rad, 35.0 * kPi / 180.0, 1e-15);
  EXPECT_NEAR(s.planner.tilt_max_agile_rad, 35.0 * kPi / 180.0, 1e-15);
  EXPECT_TRUE(s.planner.braking_rule);
  EXPECT_TRUE(s.planner.margin_recovery);
  EXPECT_EQ(s.planner.emergency_brake, EmergencyBrake::Stop);
  EXPECT_TRUE(s.supervisor.threat_memory);
  EXPECT_EQ(s.facing.rule, FacingRule::Relevant);
  EXPECT_TRUE(s.evasion.partial_fallback);
  EXPECT_EQ(s.evasion.choice, EvasionChoice::Farthest);
  EXPECT_TRUE(s.recovery.enabled);
}

TEST(ScenarioProfiles, FaithfulTurnsEveryIssue13OptionOff) {
  for (const auto& how : {std::pair<std::string, std::vector<std::string>>{base_text() + "profile: faithful\n", {}},
                          {base_text(), {"profile=faithful"}}}) {
    const auto s = sim::parse_scenario_yaml(how.first, "t.yaml", ".", how.second);
    EXPECT_EQ(s.profile, "faithful");
    EXPECT_EQ(s.perception.unknown.memory, ObstacleMemory::Ttl);
    EXPECT_EQ(s.planner.tilt_max_standard_rad, 0.0);
    EXPECT_EQ(s.planner.tilt_max_agile_rad, 0.0);
    EXPECT_FALSE(s.planner.braking_rule);
    EXPECT_FALSE(s.planner.margin_recovery);
    EXPECT_EQ(s.planner.emergency_brake, EmergencyBrake::Window);
    EXPECT_FALSE(s.supervisor.threat_memory);
    EXPECT_EQ(s.facing.rule, FacingRule::Paper);
    EXPECT_FALSE(s.evasion.partial_fallback);
    EXPECT_EQ(s.evasion.choice, EvasionChoice::First);
    EXPECT_FALSE(s.recovery.enabled);
  }
}

// paper = every faithful setting plus the calibrated O_u voxel (issue 20); the file still wins.
TEST(ScenarioProfiles, PaperIsFaithfulPlusTheCalibratedVoxel) {
  const auto* f = sim::find_profile("faithful");
  const auto* p = sim::find_profile("paper");
  ASSERT_NE(f, nullptr);
  ASSERT_NE(p, nullptr);
  for (auto kv : f->settings) EXPECT_NE(std::find(p->settings.begin(), p->settings.end(), kv), p->settings.end()) << kv;
  EXPECT_EQ(p->settings.size(), f->settings.size() + 1);
  const auto s = sim::parse_scenario_yaml(base_text(), "t.yaml", ".", {"profile=paper"});
  EXPECT_EQ(s.profile, "paper");
  EXPECT_EQ(s.perception.unknown.memory, ObstacleMemory::Ttl);
  EXPECT_FALSE(s.recovery.enabled);
  EXPECT_DOUBLE_EQ(s.perception.unknown.voxel_size_m, 0.25);
  const auto own = sim::parse_scenario_yaml(base_text() + "perception: {unknown: {voxel_size_m: 0.2}}\n", "t.yaml", ".",
                                            {"profile=paper"});
  EXPECT_DOUBLE_EQ(own.perception.unknown.voxel_size_m, 0.2);
  const auto none = sim::parse_scenario_yaml(base_text(), "t.yaml", ".", {"profile=faithful"});
  EXPECT_DOUBLE_EQ(none.perception.unknown.voxel_size_m, 0.1);
}

TEST(ScenarioProfiles, TheFileAndSetWinOverTheProfile) {
  const std::string text = base_text() + "profile: faithful\nplanner: {braking_rule: true}\nfacing: {rule: relevant}\n";
  const auto s = sim::parse_scenario_yaml(text, "t.yaml", ".", {"supervisor.threat_memory=true"});
  EXPECT_TRUE(s.planner.braking_rule);      // the file
  EXPECT_EQ(s.facing.rule, FacingRule::Relevant);
  EXPECT_TRUE(s.supervisor.threat_memory);  // --set
  EXPECT_FALSE(s.planner.margin_recovery);  // the profile
  EXPECT_EQ(s.perception.unknown.memory, ObstacleMemory::Ttl);
}

TEST(ScenarioProfiles, EveryProfileSettingIsAValidKey) {
  // Each setting alone, as --set on the minimal scenario: a typo in a profile fails here.
  for (const auto& p : sim::scenario_profiles())
    for (auto kv : p.settings) EXPECT_EQ(error_of(base_text(), {std::string(kv)}), "") << p.name << ": " << kv;
}

TEST(ScenarioProfiles, UnknownProfileIsNamedWithTheChoices) {
  const std::string e = error_of(base_text() + "profile: paperr\n");
  EXPECT_THAT(e, HasSubstr("bad.yaml:"));
  EXPECT_THAT(e, HasSubstr("unknown profile 'paperr'"));
  EXPECT_THAT(e, HasSubstr("faithful"));
  EXPECT_THAT(error_of(base_text(), {"profile=nope"}), HasSubstr("--set profile=nope"));
}

TEST(ScenarioProfiles, VehicleFileTiltLimitIsRead) {
  const test::ScopedTempDir dir;
  std::ifstream in(kVehicle);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "acceleration_max: [1.0, 1.0, 1.0, 1.5, 1.5, 1.5]";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), key + "\n  tilt_max_deg: 20");
  const auto file = dir.path() / "v.yaml";
  std::ofstream(file) << text;
  const std::string scen = "name: t\nvehicle: " + file.string() +
                           "\npath:\n  waypoints:\n    - {position: [0, 0, 1.5]}\n    - {position: [2, 0, 1.5]}\n";
  const auto s = sim::parse_scenario_yaml(scen, "t.yaml", ".");
  EXPECT_NEAR(s.vehicle.limits.tilt_max_rad, 20.0 * kPi / 180.0, 1e-15);
  text.replace(text.find("tilt_max_deg: 20"), 16, "tilt_max_deg: 200");
  std::ofstream(file) << text;
  EXPECT_THAT(error_of(scen), HasSubstr("limits.tilt_max_deg must be in [0, 180]"));
}
}  // namespace OMNIDWA_UNITY_ID
