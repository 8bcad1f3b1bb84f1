// path.plan and the global planner against the simulator's ground truth (issue 14).
#include <gtest/gtest.h>

#include "omnidwa/io/mesh_io.hpp"
#include "omnidwa/sim/ground_truth.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa/sim/scenario_path.hpp"
#include "omnidwa/sim/world.hpp"

namespace omnidwa::sim {
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

const std::filesystem::path kSrc = OMNIDWA_SOURCE_DIR;
const std::filesystem::path kCache = std::filesystem::path(OMNIDWA_BINARY_DIR) / "test_map_cache";

std::string plan_yaml(const std::string& start, const std::string& goal, const std::string& extra = "") {
  return "name: planned\nvehicle: ../vehicles/omnicopter.yaml\nworld: {known_meshes: [worlds/default.stl]}\n"
         "path:\n  plan: {start: {position: " + start + "}, goal: {position: " + goal + "}" + extra + "}\n";
}

// The default world between the default path's ends: planned, then every waypoint (and 4 poses
// between consecutive ones) checked by FCL against the TRUE geometry of the vehicle.
TEST(ScenarioPath, DefaultWorldPlanIsCollisionFreeByGroundTruth) {
  ScenarioSpec spec = parse_scenario_yaml(plan_yaml("[1, 0, 1.5]", "[12, 0, 1.5]"), "test", kSrc / "scenarios");
  ASSERT_TRUE(spec.path_plan);
  EXPECT_TRUE(spec.path.empty());  // the reader only converts
  plan_scenario_path(spec, kCache);
  ASSERT_GE(spec.path.size(), 100u);  // 0.1 m spacing over >= 11 m
  World world;
  for (const auto& f : spec.world.known_meshes) world.add_static_mesh(io::load_mesh_entry(f), true);
  GroundTruthChecker gt(spec.body, world);
  const auto& w = spec.path.waypoints();
  double min_clear = 1e9;
  for (std::size_t i = 0; i < w.size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      if (i + 1 == w.size() && k > 0) break;
      const std::size_t j = std::min(i + 1, w.size() - 1);
      const double f = k / 4.0;
      const Pose T{w[i].p_W + f * (w[j].p_W - w[i].p_W), w[i].q_W_B.slerp(f, w[j].q_W_B)};
      const GroundTruthResult g = gt.check(T);
      ASSERT_FALSE(g.contact) << "waypoint " << i << " + " << f;
      min_clear = std::min(min_clear, g.min_distance_m);
    }
  }
  EXPECT_GT(min_clear, 0.0);
  EXPECT_TRUE(w.front().p_W.isApprox(Vec3(1, 0, 1.5)));
  EXPECT_TRUE(w.back().p_W.isApprox(Vec3(12, 0, 1.5)));
}

TEST(ScenarioPath, NamedErrors) {
  // The first pillar of the default world stands at x = 4 (make-world default).
  ScenarioSpec in_pillar = parse_scenario_yaml(plan_yaml("[1, 0, 1.5]", "[4, 0.5, 1.5]"), "test", kSrc / "scenarios");
  try {
    plan_scenario_path(in_pillar, kCache);
    ADD_FAILURE() << "a goal in a pillar must not plan";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("path.plan: goal (4.000, 0.500, 1.500)"), std::string::npos) << m;
    EXPECT_NE(m.find("is in collision: sphere "), std::string::npos) << m;
    EXPECT_NE(m.find("static obstacle point"), std::string::npos) << m;
  }
  // The closed room: the goal inside is free but unreachable.
  ScenarioSpec room = parse_scenario_yaml(
      "name: room\nvehicle: ../../vehicles/omnicopter.yaml\nworld: {known_meshes: [../worlds/closed_room.stl]}\n"
      "path:\n  plan: {start: {position: [0, 0, 1.5]}, goal: {position: [8.3, 0, 1.5]}, iterations: 500}\n",
      "test", kSrc / "scenarios" / "escape");
  try {
    plan_scenario_path(room, kCache);
    ADD_FAILURE() << "the closed room must not plan";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("path.plan: no path found by bitstar within 500 iterations"), std::string::npos)
        << e.what();
  }
  // The reader rejects bad values with the file and line.
  EXPECT_THROW(parse_scenario_yaml(plan_yaml("[1, 0, 1.5]", "[12, 0, 1.5]", ", planner: prm"), "test", kSrc / "scenarios"),
               std::exception);
  EXPECT_THROW(parse_scenario_yaml(plan_yaml("[1, 0, 1.5]", "[12, 0, 1.5]", ", time_s: 0"), "test", kSrc / "scenarios"),
               std::exception);
}

}  // namespace
}  // namespace OMNIDWA_UNITY_ID
}  // namespace omnidwa::sim
