// The one omnicopter (omnidwa/sim/omnicopter.hpp): vehicles/omnicopter.yaml agrees with it,
// and the simulator's defaults (rotors, ground-truth body) are built from it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "omnidwa/io/vehicle_io.hpp"
#include "omnidwa/sim/actuators.hpp"
#include "omnidwa/sim/ground_truth.hpp"
#include "omnidwa/sim/omnicopter.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa/sim/vehicle_sim.hpp"

using namespace omnidwa;
using namespace omnidwa::sim;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

const std::filesystem::path kVehicleFile = std::filesystem::path(OMNIDWA_SOURCE_DIR) / "vehicles" / "omnicopter.yaml";

}  // namespace

TEST(Omnicopter, RotorLayoutNumbers) {
  // The yaml's comment derives the horizontal radius; the shared definition gives it exactly.
  EXPECT_EQ(omnicopter::rotor_horizontal_radius_m(), 0.43874821936960610);
  for (int k = 0; k < omnicopter::kRotorCount; ++k) {
    const Vec3 p = omnicopter::rotor_position_B(k);
    EXPECT_NEAR(p.norm(), 0.45, 1e-15) << "rotor " << k;
    EXPECT_EQ(p.z(), k % 2 == 0 ? 0.10 : -0.10);
    EXPECT_NEAR(std::atan2(p.y(), p.x()), std::remainder((22.5 + 45 * k) * M_PI / 180, 2 * M_PI), 1e-12);
    const Vec3 d = omnicopter::rotor_thrust_dir_B(k);
    EXPECT_NEAR(d.norm(), 1.0, 1e-15);
    EXPECT_NEAR(std::abs(d.z()), 1.0 / std::sqrt(3.0), 1e-15);
    EXPECT_NEAR(d.dot(Vec3(p.x(), p.y(), 0.0)), 0.0, 1e-15);  // no radial part
    // The true body's rotor discs: 0.45 m from the body z axis (see omnicopter.hpp).
    const Vec3 c = omnicopter::body_rotor_center_B(k);
    EXPECT_NEAR(c.head<2>().norm(), 0.45, 1e-15);
    EXPECT_EQ(c.z(), p.z());
  }
}

TEST(Omnicopter, VehicleFileAgreesWithTheSharedDefinition) {
  const VehicleModel file = io::load_vehicle(kVehicleFile);
  const VehicleModel code = omnicopter::planner_model();
  EXPECT_EQ(file.name, code.name);
  ASSERT_EQ(file.spheres.size(), 10u);
  ASSERT_EQ(code.spheres.size(), 10u);
  for (std::size_t i = 0; i < file.spheres.size(); ++i) {
    // The file's centres are the shared ones correctly rounded to 17 digits and written
    // mirror-symmetric: equal to within 2 ulp (< 1e-16 m).
    EXPECT_LT((file.spheres[i].center_B - code.spheres[i].center_B).norm(), 1e-15) << "sphere " << i;
    EXPECT_EQ(file.spheres[i].radius_m, code.spheres[i].radius_m) << "sphere " << i;
  }
  EXPECT_EQ(file.inflation_m, code.inflation_m);
  EXPECT_EQ(file.camera.T_B_C.p_W, code.camera.T_B_C.p_W);
  EXPECT_EQ(file.camera.T_B_C.q_W_B.coeffs(), code.camera.T_B_C.q_W_B.coeffs());
  EXPECT_EQ(file.limits.velocity_max, code.limits.velocity_max);
  EXPECT_EQ(file.limits.acceleration_max, code.limits.acceleration_max);
}

TEST(Omnicopter, SimulatorDefaultsAreBuiltFromIt) {
  const auto rotors = omnicopter_rotors();
  ASSERT_EQ(rotors.size(), static_cast<std::size_t>(omnicopter::kRotorCount));
  const auto spheres = omnicopter::planner_spheres();
  for (int k = 0; k < omnicopter::kRotorCount; ++k) {
    const auto& r = rotors[static_cast<std::size_t>(k)];
    EXPECT_EQ(r.position_B, omnicopter::rotor_position_B(k));
    EXPECT_EQ(r.position_B, spheres[static_cast<std::size_t>(k)].center_B);  // rotor spheres on the rotors
    EXPECT_EQ(r.thrust_dir_B, omnicopter::rotor_thrust_dir_B(k));
    EXPECT_EQ(r.max_thrust_N, omnicopter::kRotorMaxThrust_N);
    EXPECT_EQ(r.time_constant_s, omnicopter::kRotorTimeConstant_s);
    EXPECT_EQ(r.torque_coeff_m, omnicopter::rotor_torque_coeff_m(k));
  }
  const BodyGeometry g = BodyGeometry::omnicopter_default();
  ASSERT_EQ(g.parts.size(), 1u + 2u * omnicopter::kRotorCount);
  EXPECT_EQ(g.parts[0].size_m, omnicopter::body_box_size_m());
  for (int k = 0; k < omnicopter::kRotorCount; ++k) {
    const auto& arm = g.parts[1 + static_cast<std::size_t>(k)];
    const auto& disc = g.parts[1 + omnicopter::kRotorCount + static_cast<std::size_t>(k)];
    EXPECT_EQ(arm.size_m.x(), omnicopter::kArmWidth_m);
    EXPECT_EQ(arm.size_m.y(), omnicopter::kArmWidth_m);
    EXPECT_EQ(disc.T_B_P.p_W, omnicopter::body_rotor_center_B(k));
    EXPECT_EQ(disc.radius_m, omnicopter::kRotorDiscRadius_m);
    EXPECT_EQ(disc.length_m, omnicopter::kRotorDiscThickness_m);
  }
}

TEST(Omnicopter, FlightsTakeTheirRotorsAndBodyFromIt) {
  // What a flight with vehicles/omnicopter.yaml gets: the default rotors (the file sets no
  // rotor geometry) and the default body with its discs along the rotors' thrust axes.
  VehicleSimParams dyn;
  BodyGeometry body;
  load_vehicle_simulation(kVehicleFile, dyn, body);
  const auto rotors = omnicopter_rotors();
  ASSERT_EQ(dyn.rotors.size(), rotors.size());
  std::vector<Vec3> axes;
  for (std::size_t k = 0; k < rotors.size(); ++k) {
    EXPECT_EQ(dyn.rotors[k].position_B, rotors[k].position_B);
    EXPECT_EQ(dyn.rotors[k].thrust_dir_B, rotors[k].thrust_dir_B);
    axes.push_back(rotors[k].thrust_dir_B);
  }
  const BodyGeometry expected = BodyGeometry::omnicopter_default(axes);
  ASSERT_EQ(body.parts.size(), expected.parts.size());
  for (std::size_t i = 0; i < body.parts.size(); ++i) {
    EXPECT_EQ(body.parts[i].T_B_P.p_W, expected.parts[i].T_B_P.p_W) << body.parts[i].name;
    EXPECT_EQ(body.parts[i].T_B_P.q_W_B.coeffs(), expected.parts[i].T_B_P.q_W_B.coeffs()) << body.parts[i].name;
    EXPECT_EQ(body.parts[i].size_m, expected.parts[i].size_m) << body.parts[i].name;
    EXPECT_EQ(body.parts[i].radius_m, expected.parts[i].radius_m) << body.parts[i].name;
    EXPECT_EQ(body.parts[i].length_m, expected.parts[i].length_m) << body.parts[i].name;
  }
}
}  // namespace OMNIDWA_UNITY_ID
