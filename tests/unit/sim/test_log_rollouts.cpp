// The scenario's log block (LogSpec: log.rollouts, log.unknown_sample) in the closed loop: with
// K = 0 the log has none of the optional fields; with K > 0 the flight is the same bit for bit
// (every pose and command), each log line is the K = 0 line plus the optional fields, and the
// chosen rollout's costs are the cycle's.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "omnidwa/io/mesh_io.hpp"
#include "omnidwa/mesh.hpp"
#include "omnidwa/sim/scenario_runner.hpp"
#include "small_scenario.hpp"

using namespace omnidwa;
using namespace omnidwa::sim;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

std::vector<std::string> lines_of(const std::filesystem::path& f) {
  std::ifstream in(f);
  std::vector<std::string> v;
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

// The wall-clock fields (tools/compare_logs.py ignores the same), removed.
std::string without_wall_clock(const std::string& l) {
  static const std::regex wall(R"re("(planning_time_ms|local_map_points)":[-0-9.eE+]+,?)re");
  return std::regex_replace(l, wall, "");
}

std::string object_after(const std::string& l, const std::string& key, std::size_t from = 0) {
  const std::size_t at = l.find("\"" + key + "\":{", from);
  if (at == std::string::npos) return {};
  const std::size_t b = l.find('{', at), e = l.find('}', b);
  return l.substr(b, e - b + 1);
}

// The small straight flight past a known pillar (in the map: static rejections) and an unknown
// one the camera sees (O_u).
ScenarioSpec scene() {
  ScenarioSpec s = test::small_scenario(2.0, 300);
  const auto pillar = std::filesystem::path(OMNIDWA_BINARY_DIR) / "test_log_rollouts_pillar.stl";
  io::write_stl_binary(make_box(Vec3(1.0, -0.55, 1.5), Vec3(0.3, 0.3, 3.0)), pillar);
  s.world.known_meshes.emplace_back(pillar);
  s.world.unknown_boxes.push_back({Vec3(1.6, 1.2, 1.5), Vec3(0.3, 0.3, 3.0), Quat::Identity()});
  s.perception.camera = true;
  return s;
}

}  // namespace

TEST(LogRollouts, SameFlightBitForBitAndTheDefaultLogUnchanged) {
  const auto dir = std::filesystem::path(OMNIDWA_BINARY_DIR) / "test_log_rollouts";
  std::filesystem::remove_all(dir);
  ScenarioSpec spec = scene();
  TrialOptions opt;
  opt.keep_trajectory = true;
  opt.out_dir = dir / "k0";
  const TrialResult a = run_trial(spec, 5, opt);
  spec.log.rollouts = 4;
  spec.log.unknown_sample = 30;
  opt.out_dir = dir / "k4";
  const TrialResult b = run_trial(spec, 5, opt);

  EXPECT_EQ(b.outcome, a.outcome);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {  // bit for bit
    ASSERT_EQ(a.trajectory[i].p_W, b.trajectory[i].p_W) << i;
    ASSERT_EQ(a.trajectory[i].q_W_B.coeffs(), b.trajectory[i].q_W_B.coeffs()) << i;
  }
  const auto la = lines_of(dir / "k0/log.jsonl"), lb = lines_of(dir / "k4/log.jsonl");
  ASSERT_EQ(la.size(), lb.size());
  std::size_t with_rollouts = 0, with_rejected = 0, with_unknown = 0;
  for (std::size_t i = 0; i < la.size(); ++i) {
    for (const char* key : {"\"rollouts\"", "\"lookahead\"", "\"unknown_sample\""})
      ASSERT_EQ(la[i].find(key), std::string::npos) << "K = 0 line " << i << " has " << key;
    // Line i of K > 0 = line i of K = 0 (the commands included) + the optional fields at its end.
    const std::string sa = without_wall_clock(la[i]), sb = without_wall_clock(lb[i]);
    ASSERT_EQ(sb.compare(0, sa.size() - 1, sa, 0, sa.size() - 1), 0) << "line " << i << "\n" << sa << "\n" << sb;
    const std::string rest = sb.substr(sa.size() - 1);
    if (la[i].find("\"transition\"") != std::string::npos) {
      EXPECT_EQ(rest, "}");
      continue;
    }
    EXPECT_NE(rest.find("\"unknown_sample_stride\":"), std::string::npos) << rest;
    with_unknown += rest.find("\"unknown_sample\":[]") == std::string::npos;
    if (la[i].find("\"status\":\"ok\"") == std::string::npos) continue;
    ASSERT_EQ(rest.rfind("\"lookahead\":[", 0), 0u) << rest;
    ++with_rollouts;
    with_rejected += rest.find("\"kind\":\"rejected\"") != std::string::npos;
    // The first logged rollout is the chosen one, with the cycle's costs.
    const std::size_t first = rest.find("{\"kind\":\"chosen\"");
    ASSERT_NE(first, std::string::npos) << rest;
    EXPECT_EQ(object_after(rest, "costs", first), object_after(sa, "costs"));
    EXPECT_EQ(object_after(rest, "weighted", first), object_after(sa, "weighted"));
  }
  EXPECT_GT(with_rollouts, 10u);
  EXPECT_GT(with_rejected, 0u);
  EXPECT_GT(with_unknown, 0u);
}

TEST(LogRollouts, OutOfRangeSettingsAreRejected) {
  ScenarioSpec spec = scene();
  spec.log.rollouts = -1;
  spec.log.unknown_sample = -2;
  const auto p = spec.validate();
  std::string all;
  for (const auto& e : p) all += e + "\n";
  EXPECT_NE(all.find("log.rollouts"), std::string::npos) << all;
  EXPECT_NE(all.find("log.unknown_sample"), std::string::npos) << all;
}

// log.threats: the artificial threat messages of each cycle (the moving sphere's id and its
// reported position), and the flight is the same with or without them.
TEST(LogRollouts, ThreatMessagesLogged) {
  const auto dir = std::filesystem::path(OMNIDWA_BINARY_DIR) / "test_log_threats";
  std::filesystem::remove_all(dir);
  ScenarioSpec spec = test::small_scenario(2.0, 300);
  spec.world.moving.push_back({MovingObstacleSpec::Sphere, Vec3(1.0, 3.0, 1.5), Vec3(0.0, -0.5, 0.0), 0.15, Vec3::Constant(0.3), 0.0});
  spec.threats.source = ThreatSpec::Artificial;
  TrialOptions opt;
  opt.keep_trajectory = true;
  opt.out_dir = dir / "off";
  const TrialResult a = run_trial(spec, 2, opt);
  spec.log.threats = true;
  opt.out_dir = dir / "on";
  const TrialResult b = run_trial(spec, 2, opt);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) ASSERT_EQ(a.trajectory[i].p_W, b.trajectory[i].p_W) << i;
  const auto la = lines_of(dir / "off/log.jsonl"), lb = lines_of(dir / "on/log.jsonl");
  ASSERT_EQ(la.size(), lb.size());
  std::size_t with = 0;
  for (std::size_t i = 0; i < la.size(); ++i) {
    EXPECT_EQ(la[i].find("threat_messages"), std::string::npos);
    if (lb[i].find("\"transition\"") != std::string::npos) continue;
    EXPECT_NE(lb[i].find("\"threat_messages\":["), std::string::npos) << lb[i];
    with += lb[i].find("\"threat_messages\":[{\"id\":0,\"p\":[") != std::string::npos;
  }
  EXPECT_GT(with, 5u);
}
}  // namespace OMNIDWA_UNITY_ID
