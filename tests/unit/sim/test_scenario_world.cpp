// The scenario's `world:` block for meshes with pose and scale and for Gazebo SDF worlds.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "omnidwa/io/mesh_io.hpp"
#include "omnidwa/io/yaml_util.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa_test_support.hpp"

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace fs = std::filesystem;
using namespace omnidwa;
using ::testing::AllOf;
using ::testing::HasSubstr;

namespace {

const std::string kVehicle = std::string(OMNIDWA_SOURCE_DIR) + "/vehicles/omnicopter.yaml";
const fs::path kGazebo = fs::path(OMNIDWA_SOURCE_DIR) / "scenarios/gazebo";

std::string base_text() {
  return "name: t\nvehicle: " + kVehicle + "\npath:\n  waypoints:\n    - {position: [0, 0, 1.5]}\n    - {position: [2, 0, 1.5]}\n";
}

std::string error_of(const std::string& text, const fs::path& base = ".") {
  try {
    sim::parse_scenario_yaml(text, "bad.yaml", base);
  } catch (const io::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(ScenarioWorld, MeshEntriesTakePoseAndScaleAndTheShortFormStays) {
  const auto s = sim::parse_scenario_yaml(base_text() + R"(world:
  known_meshes:
    - worlds/pillar.stl
    - {file: worlds/shelf.dae, pose: {position: [1, 2, 0], rpy_deg: [0, 0, 90]}, scale: 0.001}
    - {file: worlds/crate.stl, pose: {quaternion: [0, 1, 0, 0]}, scale: [1, 2, 3]}
  unknown_meshes:
    - {file: worlds/box.stl, pose: {position: [3, 0, 0]}}
perception: {blind: true}
)", "t.yaml", "/base");
  ASSERT_EQ(s.world.known_meshes.size(), 3u);
  EXPECT_EQ(s.world.known_meshes[0].file, fs::path("/base/worlds/pillar.stl"));
  EXPECT_TRUE(s.world.known_meshes[0].is_identity());
  const io::MeshEntry& shelf = s.world.known_meshes[1];
  EXPECT_EQ(shelf.T_W_M.p_W, Vec3(1, 2, 0));
  EXPECT_LT((shelf.T_W_M.q_W_B * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-12);  // yaw 90 deg
  EXPECT_EQ(shelf.scale, Vec3::Constant(0.001));
  EXPECT_EQ(s.world.known_meshes[2].scale, Vec3(1, 2, 3));
  EXPECT_LT((s.world.known_meshes[2].T_W_M.q_W_B * Vec3::UnitY() + Vec3::UnitY()).norm(), 1e-12);  // 180 deg about x
  ASSERT_EQ(s.world.unknown_meshes.size(), 1u);
  EXPECT_EQ(s.world.unknown_meshes[0].T_W_M.p_W, Vec3(3, 0, 0));
  // rpy: roll about x first, then pitch about y, then yaw about z (as SDF and ROS).
  const auto r = sim::parse_scenario_yaml(
      base_text() + "world:\n  known_meshes:\n    - {file: a.stl, pose: {rpy_deg: [90, 0, 90]}}\n", "t.yaml", ".");
  const Quat q = r.world.known_meshes[0].T_W_M.q_W_B;
  EXPECT_LT((q * Vec3::UnitY() - Vec3::UnitZ()).norm(), 1e-12);  // roll takes y to z; yaw keeps z
  EXPECT_LT((q * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-12);  // yaw takes x to y
}

TEST(ScenarioWorld, BadMeshEntriesNameTheLine) {
  EXPECT_THAT(error_of(base_text() + "world:\n  known_meshes:\n    - {file: a.stl, pose: {rpy_deg: [0, 0, 1], quaternion: [1, 0, 0, 0]}}\n"),
              AllOf(HasSubstr("bad.yaml:9"), HasSubstr("not both")));
  EXPECT_THAT(error_of(base_text() + "world:\n  known_meshes:\n    - {file: a.stl, scale: 0}\n"),
              AllOf(HasSubstr("bad.yaml:9"), HasSubstr("scale must be finite and non-zero")));
  EXPECT_THAT(error_of(base_text() + "world:\n  known_meshes:\n    - {file: a.stl, sclae: 2}\n"), HasSubstr("'sclae'"));
  EXPECT_THAT(error_of(base_text() + "world:\n  known_meshes:\n    - {pose: {position: [0, 0, 0]}}\n"), HasSubstr("file"));
}

TEST(ScenarioWorld, SdfWorldBecomesKnownAndUnknownMeshes) {
  const auto s = sim::parse_scenario_yaml(base_text() + R"(world:
  known_meshes: [extra.stl]
  sdf:
    file: house.sdf
    model_paths: [models]
    unknown_models: [loose_box]
    plane_size_m: 16
    use_environment: false
perception: {camera: true}
)", "t.yaml", kGazebo);
  ASSERT_TRUE(s.world.sdf.has_value());
  EXPECT_EQ(s.world.sdf->file, kGazebo / "house.sdf");
  EXPECT_EQ(s.world.sdf->options.model_paths.at(0), kGazebo / "models");
  ASSERT_EQ(s.world.known_meshes.size(), 1u + 16u);  // the listed mesh first, then the SDF's collisions
  EXPECT_EQ(s.world.known_meshes[0].file, kGazebo / "extra.stl");
  EXPECT_EQ(s.world.known_meshes[1].name, "ground_plane::link::collision");
  ASSERT_EQ(s.world.unknown_meshes.size(), 1u);
  EXPECT_EQ(s.world.unknown_meshes[0].name, "loose_box::link::collision");
  // An unknown model needs the camera (or blind: true), like any unknown obstacle.
  EXPECT_THAT(error_of(base_text() + "world:\n  sdf: {file: house.sdf, model_paths: [models], unknown_models: [loose_box]}\n",
                       kGazebo),
              HasSubstr("camera"));
}

TEST(ScenarioWorld, SdfErrorsCarryTheScenarioLine) {
  EXPECT_THAT(error_of(base_text() + "world:\n  sdf: {file: house.sdf, use_environment: false}\n", kGazebo),
              AllOf(HasSubstr("bad.yaml:8"), HasSubstr("model://omnidwa_shelf"), HasSubstr("model search path")));
  EXPECT_THAT(error_of(base_text() + "world:\n  sdf: {file: house.sdf, model_paths: [models], non_static: maybe}\n", kGazebo),
              HasSubstr("maybe"));
  EXPECT_THAT(error_of(base_text() + "world:\n  sdf: nowhere.sdf\n", kGazebo), AllOf(HasSubstr("bad.yaml:8"), HasSubstr("nowhere.sdf")));
}
}  // namespace OMNIDWA_UNITY_ID
