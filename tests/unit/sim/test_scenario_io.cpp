#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <fstream>

#include "omnidwa/config/schema.hpp"
#include "omnidwa/io/yaml_util.hpp"
#include "omnidwa/sim/scenario_settings.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;
using ::testing::AllOf;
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

std::string error_of(const std::string& text) {
  try {
    sim::parse_scenario_yaml(text, "bad.yaml", ".");
  } catch (const io::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ScenarioIo, MinimalScenarioLoadsWithDefaults) {
  const auto s = sim::parse_scenario_yaml(base_text(), "t.yaml", ".");
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.path.size(), 2u);
  EXPECT_EQ(s.vehicle.spheres.size(), 10u);
  EXPECT_EQ(s.planner.sampler.samples, PlannerConfig{}.sampler.samples);
  EXPECT_EQ(s.body.parts.size(), 17u);  // default omnicopter body: box, 8 arms, 8 rotors
}

TEST(ScenarioIo, SpeedOptionsAreReadAndDefaultOn) {
  const auto d = sim::parse_scenario_yaml(base_text(), "t.yaml", ".");
  EXPECT_TRUE(d.planner.prune_by_cost_bound);
  EXPECT_TRUE(d.planner.best_first);
  const auto s = sim::parse_scenario_yaml(base_text() + "planner:\n  prune_by_cost_bound: true\n  best_first: false\n", "t.yaml", ".");
  EXPECT_TRUE(s.planner.prune_by_cost_bound);
  EXPECT_FALSE(s.planner.best_first);
  EXPECT_THAT(error_of(base_text() + "planner:\n  best_first: maybe\n"), HasSubstr("maybe"));
}

TEST(ScenarioIo, UnknownKeyNamesKeyFileAndLine) {
  // 'planner' is on line 7; the typo 'horizon' on line 8.
  const std::string e = error_of(base_text() + "planner:\n  horizon: 1.0\n");
  EXPECT_THAT(e, AllOf(HasSubstr("bad.yaml:8"), HasSubstr("unknown key 'horizon'")));
  EXPECT_THAT(error_of(base_text() + "colour: red\n"), AllOf(HasSubstr("bad.yaml:7"), HasSubstr("'colour'")));
}

TEST(ScenarioIo, BadValuesNameFieldAndValue) {
  EXPECT_THAT(error_of(base_text() + "planner:\n  sampler: {samples: lots}\n"), AllOf(HasSubstr("samples"), HasSubstr("lots")));
  EXPECT_THAT(error_of(base_text() + "planner:\n  horizon_s: -1\n"), HasSubstr("horizon_s"));
  EXPECT_THAT(error_of(base_text() + "planner:\n  sampler: {exploration_ratio: 0.9}\n"), HasSubstr("must be 1"));
  EXPECT_THAT(error_of(base_text() + "simulation:\n  latency: {mode: soon}\n"), HasSubstr("soon"));
  // A local map too small for the rollouts' reach is rejected.
  EXPECT_THAT(error_of(base_text() + "map: {local_radius_m: 2.0}\n"), HasSubstr("reach"));
}

TEST(ScenarioIo, RelativePathsResolveAgainstTheScenarioFolder) {
  const auto dir = test::temp_dir("scenario");
  std::filesystem::create_directories(dir / "paths");
  {
    std::ofstream f(dir / "paths" / "p.csv");
    f << "# x,y,z,qw,qx,qy,qz\n0,0,1.5,1,0,0,0\n1,0,1.5,1,0,0,0\n2,0.5,1.5,1,0,0,0\n";
  }
  {
    std::ofstream f(dir / "s.yaml");
    f << "vehicle: " << kVehicle << "\npath: {file: paths/p.csv}\n";
  }
  const auto s = sim::load_scenario(dir / "s.yaml");
  ASSERT_EQ(s.path.size(), 3u);
  EXPECT_DOUBLE_EQ(s.path.waypoints()[2].p_W.y(), 0.5);
  {
    std::ofstream f(dir / "paths" / "bad.csv");
    f << "0,0,1.5,1,0,0,0\n1,0,nan,1,0,0,0\n";
  }
  try {
    sim::load_path_file(dir / "paths" / "bad.csv");
    FAIL();
  } catch (const io::ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), AllOf(HasSubstr("bad.csv:2"), HasSubstr("finite")));
  }
}

TEST(ScenarioIo, ShippedScenariosLoad) {
  for (const char* f : {"scenarios/default.yaml", "scenarios/paper/e4_dense_path.yaml"}) {
    const auto s = sim::load_scenario(std::filesystem::path(OMNIDWA_SOURCE_DIR) / f);
    EXPECT_FALSE(s.path.empty()) << f;
    EXPECT_TRUE(s.validate().empty()) << f;
  }
  // Every shipped scenario (scenarios/**/*.yaml) loads, incl. the perception checks.
  int n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(std::filesystem::path(OMNIDWA_SOURCE_DIR) / "scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(sim::load_scenario(e.path()));
    ++n;
  }
  EXPECT_GE(n, 30);
}

namespace {

const std::string kBox = "    - {center: [1, 0, 1.5], size: [0.5, 0.5, 0.5]}\n";
const std::string kSphere = "    - {kind: sphere, position: [3, 0, 1.5], velocity: [-1, 0, 0]}\n";

}  // namespace

TEST(ScenarioIo, UnknownObstaclesWithoutCameraAreAnErrorNamingTheEntryAndTheFix) {
  // 'world' is on line 7, its list on 8, the first entry on 9.
  const std::string boxes = base_text() + "world:\n  unknown_boxes:\n" + kBox;
  EXPECT_THAT(error_of(boxes), AllOf(HasSubstr("bad.yaml:9: world.unknown_boxes[0]: an unknown box"), HasSubstr("cannot see it"),
                                     HasSubstr("set perception.camera: true"), HasSubstr("perception.blind: true to fly blind on purpose")));
  EXPECT_THAT(error_of(base_text() + "world:\n  unknown_boxes:\n" + kBox + kBox),
              HasSubstr("bad.yaml:9: world.unknown_boxes[0] (and 1 more): unknown boxes"));
  const std::string meshes = base_text() + "world:\n  unknown_meshes:\n    - worlds/pillar.stl\n";
  EXPECT_THAT(error_of(meshes), AllOf(HasSubstr("bad.yaml:9: world.unknown_meshes[0]: an unknown mesh"),
                                      HasSubstr("set perception.camera: true"), HasSubstr("perception.blind: true")));
  // The same checks on a scenario built in code (validate(); the runner calls it).
  sim::ScenarioSpec code = sim::parse_scenario_yaml(base_text(), "t.yaml", ".");
  code.world.unknown_boxes.push_back({});
  ASSERT_EQ(code.validate().size(), 1u);
  EXPECT_THAT(code.validate()[0], HasSubstr("world.unknown_boxes[0]: an unknown box"));
}

TEST(ScenarioIo, MovingObstaclesWithNeitherThreatSourceNorCameraAreAnError) {
  const std::string moving = base_text() + "world:\n  moving_obstacles:\n" + kSphere;
  EXPECT_THAT(error_of(moving), AllOf(HasSubstr("bad.yaml:9: world.moving_obstacles[0]: moving obstacle"),
                                      HasSubstr("threats.source is none"), HasSubstr("set threats.source: artificial"),
                                      HasSubstr("perception.camera: true"), HasSubstr("perception.blind: true to fly blind on purpose")));
  // Either a threat source or the camera suffices.
  EXPECT_EQ(error_of(moving + "threats: {source: artificial}\n"), "");
  EXPECT_EQ(error_of(moving + "perception: {camera: true}\n"), "");
  EXPECT_EQ(error_of(moving + "perception: {camera: true}\nthreats: {source: tracker}\n"), "");
}

TEST(ScenarioIo, BlindOnPurposeOrCameraOnAllowsUnknownObstacles) {
  const std::string world = base_text() + "world:\n  unknown_boxes:\n" + kBox + "  unknown_meshes:\n    - worlds/pillar.stl\n" +
                            "  moving_obstacles:\n" + kSphere;
  const auto blind = sim::parse_scenario_yaml(world + "perception: {blind: true}\n", "t.yaml", ".");
  EXPECT_TRUE(blind.perception.blind);
  EXPECT_FALSE(blind.perception.camera);
  EXPECT_EQ(blind.world.unknown_boxes.size(), 1u);
  EXPECT_EQ(blind.world.moving.size(), 1u);
  EXPECT_EQ(error_of(world + "perception: {camera: true}\n"), "");
  EXPECT_FALSE(sim::parse_scenario_yaml(base_text(), "t.yaml", ".").perception.blind);  // off by default
  // --set works too, and blind contradicts the camera.
  EXPECT_NO_THROW(sim::parse_scenario_yaml(world, "t.yaml", ".", {"perception.blind=true"}));
  EXPECT_THAT(error_of(world + "perception:\n  camera: true\n  blind: true\n"),
              HasSubstr("perception.blind: true contradicts perception.camera: true"));
}

TEST(ScenarioIo, SupervisorExperimentAndLabelsAreRead) {
  const auto s = sim::parse_scenario_yaml(base_text() +
                                              "experiment: e6\nlabels: {geometry: centred, weights: wc1}\n"
                                              "supervisor: {stall_time_s: 7, stall_progress_m: 0.2, evasion_lookahead_s: 0.1}\n",
                                          "t.yaml", ".");
  EXPECT_EQ(s.experiment, "e6");
  EXPECT_EQ(s.labels.at("geometry"), "centred");
  EXPECT_EQ(s.labels.at("weights"), "wc1");
  EXPECT_EQ(s.supervisor.stall_time_s, 7.0);
  EXPECT_EQ(s.supervisor.stall_progress_m, 0.2);
  EXPECT_EQ(s.supervisor.evasion_lookahead_s, 0.1);
  const auto d = sim::parse_scenario_yaml(base_text(), "t.yaml", ".");
  EXPECT_EQ(d.experiment, "");
  EXPECT_TRUE(d.labels.empty());
  EXPECT_EQ(d.supervisor.stall_time_s, SupervisorParams{}.stall_time_s);
}

TEST(ScenarioIo, OutOfRangeValuesNameFileLineKeyAndRange) {
  // 'planner' is on line 7, 'sampler' on 8.
  EXPECT_THAT(error_of(base_text() + "planner:\n  sampler:\n    samples: 0\n"),
              HasSubstr("bad.yaml:9: planner.sampler.samples must be in [1, 1000000], got 0"));
  EXPECT_THAT(error_of(base_text() + "supervisor: {stall_time_s: 0}\n"),
              HasSubstr("bad.yaml:7: supervisor.stall_time_s must be in (0, 1e+05], got 0"));
  EXPECT_THAT(error_of(base_text() + "perception: {camera_params: {horizontal_fov_deg: 180}}\n"),
              HasSubstr("perception.camera_params.horizontal_fov_deg must be in (0, 180), got 180"));
  // stall_time_s moved to supervisor: (held once, in SupervisorParams).
  EXPECT_THAT(error_of(base_text() + "simulation: {stall_time_s: 10}\n"), HasSubstr("unknown key 'stall_time_s' in 'scenario.simulation'"));
}

TEST(ScenarioIo, SetOverridesUseTheSameChecks) {
  const auto s = sim::parse_scenario_yaml(base_text(), "t.yaml", ".",
                                          {"planner.sampler.samples=123", "name=renamed", "planner.weights.agile.clear=1",
                                           "map.backend=kdtree", "randomization.start_position_m=[0.1, 0, 0]"});
  EXPECT_EQ(s.planner.sampler.samples, 123);
  EXPECT_EQ(s.name, "renamed");
  EXPECT_EQ(s.planner.agile.clear, 1.0);
  EXPECT_EQ(s.local_map.backend, StaticBackend::KdTree);
  EXPECT_EQ(s.randomization.start_position_m, Vec3(0.1, 0, 0));
  try {
    sim::parse_scenario_yaml(base_text(), "t.yaml", ".", {"planner.sampler.samples=0"});
    FAIL();
  } catch (const io::ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("--set planner.sampler.samples=0: planner.sampler.samples must be in [1, 1000000], got 0"));
  }
}

TEST(ScenarioIo, EveryDescribedSettingIsAcceptedAtItsDefault) {
  // Every key of the reference table (but the hand-read ones) set to its default via --set:
  // the reader knows every described key, and the defaults are in range.
  std::vector<std::string> sets;
  for (const auto& r : config::schema_of<sim::ScenarioSpec>())
    if (r.type != "mapping" && r.type != "file" && r.type != "pose" && r.key != "labels")
      sets.push_back(r.key + "=" + (r.default_value == "\"\"" ? std::string("''") : r.default_value));
  EXPECT_GT(sets.size(), 100u);
  const auto s = sim::parse_scenario_yaml(base_text(), "t.yaml", ".", sets);
  const auto d = sim::parse_scenario_yaml(base_text(), "t.yaml", ".");
  EXPECT_EQ(s.planner.sampler.samples, d.planner.sampler.samples);
  EXPECT_NEAR(s.planner.path.goal_tolerance_rad, d.planner.path.goal_tolerance_rad, 1e-10);  // the table rounds degrees
}

TEST(ScenarioIo, OneVehicleReaderChecksTheSimulatorSections) {
  const auto dir = test::temp_dir("vehicle_one_reader");
  const std::string text = io::read_text_file(kVehicle) + "\nsimulation:\n  mass_kgg: 3\n";
  {
    std::ofstream f(dir / "v.yaml");
    f << text;
  }
  sim::VehicleSimParams dyn = sim::VehicleSimParams::omnicopter_default();
  sim::BodyGeometry body;
  try {
    sim::load_vehicle_file(dir / "v.yaml", dyn, body);
    FAIL();
  } catch (const io::ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("unknown key 'mass_kgg' in 'vehicle.simulation'"));
  }
}

namespace {

// Sets each described number just outside its range (one at a time) and expects the whole
// scenario's validate() to reject it: the descriptions and the validators agree, also where a
// struct's validate() is still written by hand (camera, ground truth, static map).
struct OutOfRangeProbe {
  sim::ScenarioSpec* root;
  std::string prefix;
  int probed = 0;
  std::string name(const char* k) const { return prefix.empty() ? k : prefix + "." + k; }
  void expect_rejected(const char* k, const std::string& what) {
    EXPECT_FALSE(root->validate().empty()) << name(k) << " = " << what << " is accepted";
    ++probed;
  }
  template <class T>
  void probe(const char* k, T& x, config::Range r, double scale) {
    if (!r.checked) return;
    const T old = x;
    if (r.has_lo() && (!std::is_unsigned_v<T> || r.lo > 0)) {
      x = static_cast<T>((r.lo_open ? r.lo : r.lo - 1) * scale);
      expect_rejected(k, std::to_string(x));
      x = old;
    }
    if (r.has_hi()) {
      x = static_cast<T>((r.hi_open ? r.hi : r.hi + 1) * scale);
      expect_rejected(k, std::to_string(x));
      x = old;
    }
  }
  void number(const char* k, double& x, config::Range r, const char*, const char*) { probe(k, x, r, 1.0); }
  template <class I>
  void integer(const char* k, I& x, config::Range r, const char*, const char*) {
    probe(k, x, r, 1.0);
  }
  void angle_deg(const char* k, double& x, config::Range r, const char*) { probe(k, x, r, config::kDegToRad); }
  void flag(const char*, bool&, const char*) {}
  template <class E>
  void choice(const char*, E&, std::initializer_list<config::Choice<E>>, const char*) {}
  void vec3(const char*, Vec3&, config::Range, const char*, const char*) {}
  void text(const char*, std::string&, const char*) {}
  void string_map(const char*, std::map<std::string, std::string>&, const char*) {}
  void custom(const char*, const char*, const char*) {}
  template <class F>
  void section(const char* k, const char*, F&& body) {
    OutOfRangeProbe sub{root, name(k)};
    body(sub);
    probed += sub.probed;
  }
  template <class T>
  void group(const char* k, T& s, const char* doc) {
    section(k, doc, [&](auto& sub) { describe(s, sub); });
  }
};

}  // namespace

TEST(ScenarioIo, ValidateRejectsEveryValueOutsideItsDescribedRange) {
  auto s = sim::parse_scenario_yaml(base_text(), "t.yaml", ".");
  ASSERT_TRUE(s.validate().empty());
  OutOfRangeProbe p{&s, ""};
  describe(s, p);
  EXPECT_GT(p.probed, 60);
  EXPECT_TRUE(s.validate().empty());  // every value restored
}
}  // namespace OMNIDWA_UNITY_ID
