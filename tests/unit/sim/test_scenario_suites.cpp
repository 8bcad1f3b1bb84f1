// Every scenario of the safety suite (scenarios/safety, issue 13) and the escape suite
// (scenarios/escape, issue 14) loads and validates, so a format change breaks loudly; and
// the suites keep the properties docs/safety-suites.md states (randomised trials, a camera
// wherever there are unknown obstacles, worlds that exist).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "omnidwa/sim/scenario_io.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

std::vector<std::filesystem::path> suite_files(const char* folder) {
  std::vector<std::filesystem::path> out;
  const auto dir = std::filesystem::path(OMNIDWA_SOURCE_DIR) / "scenarios" / folder;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

bool randomised(const sim::RandomizationSpec& r) {
  return r.start_position_m.norm() > 0.0 || r.start_yaw_deg > 0.0 || r.obstacle_position_m.norm() > 0.0;
}

void check_suite(const char* folder, std::size_t at_least) {
  const auto files = suite_files(folder);
  EXPECT_GE(files.size(), at_least) << folder;
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    sim::ScenarioSpec s;
    ASSERT_NO_THROW(s = sim::load_scenario(f));
    const auto problems = s.validate();
    EXPECT_TRUE(problems.empty()) << (problems.empty() ? "" : problems.front());
    EXPECT_FALSE(s.path.empty());
    EXPECT_TRUE(randomised(s.randomization)) << "trials must differ";
    for (const auto& m : s.world.known_meshes) EXPECT_TRUE(std::filesystem::exists(m.file)) << m.file;
    // Unknown obstacles only make sense with a camera that can see them (issue 13.5).
    if (!s.world.unknown_boxes.empty() || !s.world.unknown_meshes.empty()) {
      EXPECT_TRUE(s.perception.camera);
    }
    if (!s.world.moving.empty()) {
      EXPECT_NE(s.threats.source, sim::ThreatSpec::None);
    }
  }
}

}  // namespace

TEST(ScenarioSuites, SafetySuiteLoads) { check_suite("safety", 8); }

TEST(ScenarioSuites, EscapeSuiteLoads) { check_suite("escape", 9); }
}  // namespace OMNIDWA_UNITY_ID
