#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "omnidwa/io/vehicle_io.hpp"
#include "omnidwa/io/yaml_util.hpp"

namespace omnidwa::io {
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kShipped = fs::path(OMNIDWA_SOURCE_DIR) / "vehicles" / "omnicopter.yaml";

// A small valid vehicle; tests break one line of it at a time. Line numbers (1-based) matter.
const std::string kValid =
    "name: test\n"                                             // 1
    "spheres:\n"                                               // 2
    "  - {center: [0.1, 0.0, 0.0], radius_m: 0.1}\n"           // 3
    "  - center: [-0.1, 0.0, 0.0]\n"                           // 4
    "    radius_m: 0.1\n"                                      // 5
    "inflation_m: 0.05\n"                                      // 6
    "limits:\n"                                                // 7
    "  velocity_max: [1, 1, 1, 1, 1, 1]\n"                     // 8
    "  acceleration_max: [1, 1, 1, 1.5, 1.5, 1.5]\n";          // 9

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The ConfigError message of parsing `text` (fails the test if it parses).
std::string error_of(const std::string& text, int* line = nullptr) {
  try {
    parse_vehicle_yaml(text, "test.yaml");
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.source(), "test.yaml");
    if (line) *line = e.line();
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError for:\n" << text;
  return {};
}

class TempFile {
 public:
  TempFile(const std::string& name, const std::string& text)
      : path_(fs::temp_directory_path() /
              ("omnidwa_vehicle_io_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
               "_" + name)) {
    std::ofstream(path_) << text;
  }
  ~TempFile() { fs::remove(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

TEST(VehicleIo, ShippedFileLoads) {
  const VehicleModel m = load_vehicle(kShipped);
  EXPECT_EQ(m.name, "omnicopter");
  ASSERT_EQ(m.spheres.size(), 10u);
  EXPECT_DOUBLE_EQ(m.inflation_m, 0.05);
  int rotors = 0;
  for (const auto& s : m.spheres) {
    if (s.radius_m != 0.12) continue;
    ++rotors;
    EXPECT_NEAR(s.center_B.norm(), 0.45, 1e-12);
    EXPECT_NEAR(std::abs(s.center_B.z()), 0.10, 1e-15);
    // Azimuth 22.5 + 45 k degrees.
    const double az = std::atan2(s.center_B.y(), s.center_B.x()) * 180.0 / M_PI;
    const double k = (az - 22.5) / 45.0;
    EXPECT_NEAR(k, std::round(k), 1e-12) << az;
  }
  EXPECT_EQ(rotors, 8);
  // Rotor z alternates with azimuth: consecutive rotor spheres in the file have opposite z.
  for (int k = 0; k < 8; ++k)
    EXPECT_DOUBLE_EQ(m.spheres[k].center_B.z(), k % 2 == 0 ? 0.10 : -0.10) << k;
  for (int i = 8; i < 10; ++i) {
    EXPECT_DOUBLE_EQ(m.spheres[i].radius_m, 0.291);
    EXPECT_DOUBLE_EQ(std::abs(m.spheres[i].center_B.y()), 0.1175);
    EXPECT_EQ(m.spheres[i].center_B.x(), 0.0);
    EXPECT_EQ(m.spheres[i].center_B.z(), 0.0);
  }
  // The body spheres cover every corner of the 0.47 x 0.47 x 0.25 m box.
  for (double x : {-0.235, 0.235})
    for (double y : {-0.235, 0.235})
      for (double z : {-0.125, 0.125}) {
        const Vec3 corner(x, y, z);
        bool covered = false;
        for (int i = 8; i < 10; ++i)
          covered |= (corner - m.spheres[i].center_B).norm() <= m.spheres[i].radius_m;
        EXPECT_TRUE(covered) << corner.transpose();
      }
  const std::array<double, 6> v{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  const std::array<double, 6> a{1.0, 1.0, 1.0, 1.5, 1.5, 1.5};
  EXPECT_EQ(m.limits.velocity_max, v);
  EXPECT_EQ(m.limits.acceleration_max, a);
  EXPECT_TRUE(m.validate().empty());
}

TEST(VehicleIo, ShippedCameraLooksAlongBodyX) {
  const VehicleModel m = load_vehicle(kShipped);
  EXPECT_TRUE(m.camera.T_B_C.p_W.isApprox(Vec3(0.25, 0.0, 0.0), 1e-15));
  EXPECT_LT((m.camera.optical_axis_B() - Vec3::UnitX()).norm(), 1e-12);
  const Quat& q = m.camera.T_B_C.q_W_B;
  EXPECT_LT((q * Vec3::UnitX() - Vec3(0, -1, 0)).norm(), 1e-12);  // camera right = body -y
  EXPECT_LT((q * Vec3::UnitY() - Vec3(0, 0, -1)).norm(), 1e-12);  // camera down = body -z
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
}

TEST(VehicleIo, ShippedBoundingSphere) {
  // By hand: the sphere set is symmetric under x -> -x, y -> -y, z -> -z (rotor k+4 mirrors
  // rotor k), so the bounding-box centre is the origin. Rotor spheres reach 0.45 + 0.12 =
  // 0.57 m from it, body spheres 0.1175 + 0.291 = 0.4085 m: the radius is 0.57 m.
  const VehicleModel m = load_vehicle(kShipped);
  const Sphere b = m.bounding_sphere();
  EXPECT_LT(b.center_B.norm(), 1e-12);
  EXPECT_NEAR(b.radius_m, 0.57, 1e-12);
  EXPECT_NEAR(b.radius_m + m.inflation_m, 0.62, 1e-12);
}

TEST(VehicleIo, ValidTextParsesAndOptionalKeysKeepDefaults) {
  const VehicleModel m = parse_vehicle_yaml(replace(kValid, "name: test\n", ""), "test.yaml");
  EXPECT_EQ(m.name, VehicleModel{}.name);
  ASSERT_EQ(m.spheres.size(), 2u);
  EXPECT_TRUE(m.spheres[1].center_B.isApprox(Vec3(-0.1, 0, 0)));
  EXPECT_DOUBLE_EQ(m.spheres[1].radius_m, 0.1);
  EXPECT_TRUE(m.camera.T_B_C.p_W.isZero());
  EXPECT_TRUE(m.camera.T_B_C.q_W_B.isApprox(CameraMount{}.T_B_C.q_W_B));
  EXPECT_TRUE(m.camera.optical_axis_B().isApprox(Vec3::UnitX()));  // default: looking forward
}

TEST(VehicleIo, SimulationAndBodySectionsAreAcceptedAndIgnored) {
  const std::string text = kValid +
                           "simulation:\n  mass_kg: 4.0\n  anything: [1, 2]\n"
                           "body:\n  - {box: [0.47, 0.47, 0.25]}\n";
  EXPECT_EQ(parse_vehicle_yaml(text, "test.yaml").spheres.size(), 2u);
}

TEST(VehicleIo, UnknownTopLevelKeyNamesFileLineAndKey) {
  const TempFile f("unknown_key.yaml", kValid + "fooo: 1\n");  // line 10
  try {
    load_vehicle(f.path());
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_THAT(msg, HasSubstr(f.path().string() + ":10:"));
    EXPECT_THAT(msg, HasSubstr("unknown key 'fooo' in 'vehicle'"));
    EXPECT_THAT(msg, HasSubstr("inflation_m"));  // the allowed keys are listed
    EXPECT_EQ(e.line(), 10);
    EXPECT_EQ(e.source(), f.path().string());
  }
}

TEST(VehicleIo, TypoInsideSphereEntryNamesItsPath) {
  std::string text = kValid;
  text = replace(text, "spheres:\n", "spheres:\n  - {center: [0, 0, 0], radius_m: 0.1}\n");
  // Now entries are [0] line 3, [1] line 4, [2] lines 5-6; [3] goes to lines 7-8.
  const std::string four = replace(text, "inflation_m", "  - center: [0, 0, 0]\n    radius_m: 0.1\ninflation_m");
  // A misspelt required key: reported at the misspelling, not as a bare "missing".
  int line = 0;
  std::string msg = error_of(replace(four, "    radius_m: 0.1\ninflation_m", "    raduis_m: 0.1\ninflation_m"), &line);
  EXPECT_THAT(msg, HasSubstr("test.yaml:8: vehicle.spheres[3]: missing required key 'radius_m' "
                             "(is 'raduis_m' on this line a misspelling?)"));
  EXPECT_EQ(line, 8);
  // An extra key next to correct ones.
  msg = error_of(replace(four, "    radius_m: 0.1\ninflation_m", "    radius_m: 0.1\n    colour: red\ninflation_m"), &line);
  EXPECT_THAT(msg, HasSubstr("test.yaml:9: unknown key 'colour' in 'vehicle.spheres[3]' "
                             "(allowed: center, radius_m)"));
  EXPECT_EQ(line, 9);
  // A misspelt optional key gets a suggestion.
  EXPECT_THAT(error_of(replace(kValid, "name:", "nmae:")),
              HasSubstr("test.yaml:1: unknown key 'nmae' in 'vehicle' (did you mean 'name'?"));
}

TEST(VehicleIo, MissingRequiredKeysAreErrors) {
  EXPECT_THAT(error_of(replace(kValid, "inflation_m: 0.05\n", "")),
              HasSubstr("missing required key 'inflation_m'"));
  EXPECT_THAT(error_of(replace(kValid, "  acceleration_max: [1, 1, 1, 1.5, 1.5, 1.5]\n", "")),
              HasSubstr("vehicle.limits: missing required key 'acceleration_max'"));
  EXPECT_THAT(error_of(replace(kValid, "    radius_m: 0.1\n", "")),
              HasSubstr("vehicle.spheres[1]: missing required key 'radius_m'"));
  const std::string no_limits = kValid.substr(0, kValid.find("limits:"));
  EXPECT_THAT(error_of(no_limits), HasSubstr("missing required key 'limits'"));
  const std::string no_spheres = replace(
      replace(replace(kValid, "spheres:\n", ""), "  - {center: [0.1, 0.0, 0.0], radius_m: 0.1}\n", ""),
      "  - center: [-0.1, 0.0, 0.0]\n    radius_m: 0.1\n", "");
  EXPECT_THAT(error_of(no_spheres), HasSubstr("missing required key 'spheres'"));
}

TEST(VehicleIo, StringRadiusNamesFieldAndValue) {
  int line = 0;
  const std::string msg = error_of(replace(kValid, "radius_m: 0.1\n", "radius_m: abc\n"), &line);
  EXPECT_THAT(msg, HasSubstr("test.yaml:5:"));
  EXPECT_THAT(msg, HasSubstr("vehicle.spheres[1].radius_m"));
  EXPECT_THAT(msg, HasSubstr("'abc'"));
  EXPECT_EQ(line, 5);
  // A quoted number is a string, not a number.
  EXPECT_THAT(error_of(replace(kValid, "inflation_m: 0.05", "inflation_m: \"0.05\"")),
              HasSubstr("vehicle.inflation_m: expected a finite number, got string \"0.05\""));
  EXPECT_THAT(error_of(replace(kValid, "inflation_m: 0.05", "inflation_m: [0.05]")),
              HasSubstr("vehicle.inflation_m: expected a finite number, got a sequence"));
  EXPECT_THAT(error_of(replace(kValid, "inflation_m: 0.05", "inflation_m:")),
              HasSubstr("vehicle.inflation_m: expected a finite number, got null"));
  EXPECT_THAT(error_of(replace(kValid, "inflation_m: 0.05", "inflation_m: 0.05m")),
              HasSubstr("got '0.05m'"));
  EXPECT_THAT(error_of(replace(kValid, "center: [-0.1, 0.0, 0.0]", "center: [-0.1, zero, 0.0]")),
              HasSubstr("test.yaml:4: vehicle.spheres[1].center[1]: expected a finite number, got 'zero'"));
  EXPECT_THAT(error_of(replace(kValid, "name: test", "name: [a, b]")),
              HasSubstr("vehicle.name: expected a string"));
  EXPECT_THAT(error_of(replace(kValid, "limits:\n", "limits: 3\nx:\n")),
              HasSubstr("vehicle.limits: expected a mapping, got '3'"));
}

TEST(VehicleIo, NonFiniteNumbersAreErrors) {
  for (const char* bad : {".nan", ".NaN", ".inf", "-.inf", "+.Inf", "nan", "inf", "1e999"}) {
    SCOPED_TRACE(bad);
    EXPECT_THAT(error_of(replace(kValid, "radius_m: 0.1\n", std::string("radius_m: ") + bad + "\n")),
                HasSubstr("test.yaml:5: vehicle.spheres[1].radius_m: expected a finite number, got '" +
                          std::string(bad) + "'"));
  }
  EXPECT_THAT(error_of(replace(kValid, "inflation_m: 0.05", "inflation_m: .inf")),
              HasSubstr("vehicle.inflation_m: expected a finite number, got '.inf'"));
  EXPECT_THAT(error_of(replace(kValid, "velocity_max: [1, 1, 1, 1, 1, 1]",
                               "velocity_max: [1, 1, .nan, 1, 1, 1]")),
              HasSubstr("test.yaml:8: vehicle.limits.velocity_max[2]: expected a finite number, got '.nan'"));
}

TEST(VehicleIo, WrongLengthsAreErrors) {
  EXPECT_THAT(error_of(replace(kValid, "[1, 1, 1, 1, 1, 1]", "[1, 1, 1, 1, 1]")),
              HasSubstr("vehicle.limits.velocity_max: expected a sequence of 6 finite numbers, got a "
                        "sequence of 5 item(s)"));
  EXPECT_THAT(error_of(replace(kValid, "center: [-0.1, 0.0, 0.0]", "center: [-0.1, 0.0]")),
              HasSubstr("vehicle.spheres[1].center: expected [x, y, z], got a sequence of 2 item(s)"));
  EXPECT_THAT(error_of(replace(kValid, "spheres:\n", "spheres: {a: 1}\nx:\n")),
              HasSubstr("vehicle.spheres: expected a sequence, got a mapping"));
}

TEST(VehicleIo, ValidateProblemsAreAllReportedWithFieldValueAndLine) {
  std::string text = replace(kValid, "radius_m: 0.1}", "radius_m: -0.25}");
  text = replace(text, "    radius_m: 0.1\n", "    radius_m: 0\n");
  text = replace(text, "inflation_m: 0.05", "inflation_m: -0.5");
  text = replace(text, "velocity_max: [1, 1, 1, 1, 1, 1]", "velocity_max: [1, 1, 1, 1, 0, 1]");
  text = replace(text, "acceleration_max: [1, 1, 1, 1.5, 1.5, 1.5]",
                 "acceleration_max: [1, -2, 1, 1.5, 1.5, 1.5]");
  int line = -1;
  const std::string msg = error_of(text, &line);
  EXPECT_EQ(line, 0);  // many lines: each problem carries its own
  EXPECT_THAT(msg, HasSubstr("test.yaml: invalid vehicle, 5 problem(s):"));
  EXPECT_THAT(msg, HasSubstr("test.yaml:3: spheres[0].radius_m must be finite and > 0, got -0.25"));
  EXPECT_THAT(msg, HasSubstr("test.yaml:5: spheres[1].radius_m must be finite and > 0, got 0"));
  EXPECT_THAT(msg, HasSubstr("test.yaml:6: inflation_m must be finite and >= 0, got -0.5"));
  EXPECT_THAT(msg, HasSubstr("test.yaml:8: limits.velocity_max.wy must be finite and > 0, got 0"));
  EXPECT_THAT(msg, HasSubstr("test.yaml:9: limits.acceleration_max.vy must be finite and > 0, got -2"));
}

TEST(VehicleIo, NoSpheresIsAValidateProblem) {
  std::string text = replace(kValid, "spheres:\n", "spheres: []\n");
  text = replace(text, "  - {center: [0.1, 0.0, 0.0], radius_m: 0.1}\n", "");
  text = replace(text, "  - center: [-0.1, 0.0, 0.0]\n    radius_m: 0.1\n", "");
  const std::string msg = error_of(text);
  EXPECT_THAT(msg, HasSubstr("invalid vehicle, 1 problem(s)"));
  EXPECT_THAT(msg, HasSubstr("test.yaml:2: spheres: at least one sphere is required, got none"));
}

TEST(VehicleIo, CameraOrientationForms) {
  const std::string base = kValid + "camera:\n  position: [0.25, 0, 0]\n";
  const VehicleModel q = parse_vehicle_yaml(base + "  orientation: [0.5, -0.5, 0.5, -0.5]\n", "t");
  const VehicleModel rpy = parse_vehicle_yaml(base + "  orientation: {rpy_deg: [-90, 0, -90]}\n", "t");
  EXPECT_LT(q.camera.T_B_C.q_W_B.angularDistance(rpy.camera.T_B_C.q_W_B), 1e-12);
  EXPECT_LT((rpy.camera.optical_axis_B() - Vec3::UnitX()).norm(), 1e-12);
  // Yaw alone turns body x toward body y.
  const VehicleModel yaw = parse_vehicle_yaml(base + "  orientation: {rpy_deg: [0, 0, 90]}\n", "t");
  EXPECT_LT((yaw.camera.T_B_C.q_W_B * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-12);
  // Rounded literals are normalised; a quaternion far from unit norm is an error.
  const VehicleModel rounded =
      parse_vehicle_yaml(base + "  orientation: [0.7071, 0, 0, 0.7071]\n", "t");
  EXPECT_NEAR(rounded.camera.T_B_C.q_W_B.norm(), 1.0, 1e-15);
  EXPECT_THAT(error_of(base + "  orientation: [1, 1, 0, 0]\n"),
              HasSubstr("test.yaml:12: vehicle.camera.orientation: expected a unit quaternion"));
  EXPECT_THAT(error_of(base + "  orientation: [0, 0, 0, 0]\n"), HasSubstr("norm 0"));
  EXPECT_THAT(error_of(base + "  orientation: {rpy: [0, 0, 0]}\n"),
              HasSubstr("test.yaml:12: vehicle.camera.orientation: missing required key 'rpy_deg' "
                        "(is 'rpy' on this line a misspelling?)"));
  EXPECT_THAT(error_of(base + "  orientation: {rpy_deg: [0, 0, 0], wxyz: [1, 0, 0, 0]}\n"),
              HasSubstr("unknown key 'wxyz' in 'vehicle.camera.orientation' (allowed: rpy_deg)"));
  EXPECT_THAT(error_of(replace(kValid, "radius_m: 0.1}", "radius_m: 0.1, radius: 0.1}")),
              HasSubstr("unknown key 'radius' in 'vehicle.spheres[0]' (did you mean 'radius_m'? "
                        "allowed: center, radius_m)"));
  EXPECT_THAT(error_of(base + "  orientation: [1, 0, 0]\n"),
              HasSubstr("expected a quaternion [w, x, y, z] or {rpy_deg: [roll, pitch, yaw]}"));
  // A partial camera is a mistake, not a default.
  EXPECT_THAT(error_of(base), HasSubstr("vehicle.camera: missing required key 'orientation'"));
}

TEST(VehicleIo, SyntaxErrorNamesFileAndLine) {
  int line = 0;
  const std::string msg = error_of(replace(kValid, "[1, 1, 1, 1, 1, 1]", "[1, 1, 1, 1, 1, 1"), &line);
  EXPECT_THAT(msg, HasSubstr("YAML syntax error"));
  EXPECT_GE(line, 8);
  EXPECT_THAT(msg, HasSubstr("test.yaml:" + std::to_string(line) + ":"));
}

TEST(VehicleIo, DuplicateKeysAreErrors) {
  EXPECT_THAT(error_of(kValid + "inflation_m: 0.1\n"),
              HasSubstr("test.yaml:10: duplicate key 'inflation_m' in 'vehicle' (first at line 6)"));
  EXPECT_THAT(error_of(replace(kValid, "radius_m: 0.1}", "radius_m: 0.1, radius_m: 0.2}")),
              HasSubstr("duplicate key 'radius_m' in 'vehicle.spheres[0]'"));
}

TEST(VehicleIo, DocumentShapeErrors) {
  EXPECT_THAT(error_of(""), HasSubstr("test.yaml: empty document"));
  EXPECT_THAT(error_of("# only a comment\n"), HasSubstr("test.yaml: empty document"));
  EXPECT_THAT(error_of("- 1\n- 2\n"), HasSubstr("expected a mapping at the top level"));
  EXPECT_THAT(error_of(kValid + "---\nname: again\n"), HasSubstr("expected one YAML document, found 2"));
}

TEST(VehicleIo, MissingFileNamesIt) {
  const fs::path p = fs::temp_directory_path() / "omnidwa_no_such_vehicle.yaml";
  try {
    load_vehicle(p);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr(p.string()));
    EXPECT_THAT(std::string(e.what()), HasSubstr("cannot open"));
  }
}

}  // namespace
}  // namespace OMNIDWA_UNITY_ID
}  // namespace omnidwa::io
