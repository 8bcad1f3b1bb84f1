// Issue 15: the simulator's fault injection (faults.hpp): the generators, their seeding, the
// `faults:` block, and the lost rotor in the thrust allocation.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "omnidwa/io/yaml_util.hpp"
#include "omnidwa/sim/actuators.hpp"
#include "omnidwa/sim/faults.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;
using namespace omnidwa::sim;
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
    parse_scenario_yaml(text, "bad.yaml", ".");
  } catch (const io::ConfigError& e) {
    return e.what();
  }
  return "";
}

VehicleState truth_at(double x) {
  VehicleState s;
  s.T_W_B.p_W = Vec3(x, 1.0, 1.5);
  s.twist_B.v_B = Vec3(0.5, 0.0, 0.0);
  return s;
}

}  // namespace

TEST(Faults, AllOffChangeNothingAndDrawNothing) {
  const FaultSpec off;
  EXPECT_FALSE(off.active());
  EXPECT_TRUE(off.validate().empty());
  FaultInjector f(off, 3);
  VehicleState out;
  ASSERT_TRUE(f.odometry(0.0, truth_at(1.0), out));
  EXPECT_EQ(out.T_W_B.p_W, truth_at(1.0).T_W_B.p_W);
  EXPECT_EQ(out.T_W_B.q_W_B.coeffs(), Quat::Identity().coeffs());
  EXPECT_EQ(out.twist_B.v_B, truth_at(1.0).twist_B.v_B);
  EXPECT_FALSE(f.drop_frame());
  EXPECT_EQ(f.latency_spike_s(), 0.0);
  const Disturbance d = f.disturbance(10.0);
  EXPECT_EQ(d.force_W, Vec3::Zero());
  EXPECT_EQ(d.wind_W, Vec3::Zero());
}

TEST(Faults, OdometryNoiseAndBiasHaveTheirStatistics) {
  FaultSpec s;
  s.odometry.position_noise_m = 0.02;
  s.odometry.attitude_noise_deg = 1.0;
  s.odometry.velocity_noise_mps = 0.05;
  s.odometry.position_bias_m = Vec3(0.1, 0.0, 0.0);
  FaultInjector f(s, 11);
  const int n = 4000;
  double sum_x = 0, sum_y2 = 0, sum_angle2 = 0, sum_v2 = 0;
  for (int i = 0; i < n; ++i) {
    VehicleState out;
    ASSERT_TRUE(f.odometry(0.2 * i, truth_at(1.0), out));
    const Vec3 e = out.T_W_B.p_W - truth_at(1.0).T_W_B.p_W;
    sum_x += e.x();
    sum_y2 += e.y() * e.y();
    const double a = out.T_W_B.q_W_B.angularDistance(Quat::Identity()) * 180.0 / kPi;
    sum_angle2 += a * a;
    sum_v2 += (out.twist_B.v_B - truth_at(1.0).twist_B.v_B).squaredNorm();
  }
  EXPECT_NEAR(sum_x / n, 0.1, 0.002);                    // the bias
  EXPECT_NEAR(std::sqrt(sum_y2 / n), 0.02, 0.002);        // sigma per axis
  EXPECT_NEAR(std::sqrt(sum_angle2 / n), std::sqrt(3.0), 0.1);  // 1 deg per axis: sqrt(3) deg in all
  EXPECT_NEAR(std::sqrt(sum_v2 / n), 0.05 * std::sqrt(3.0), 0.005);
}

TEST(Faults, SameSeedSameFaultsOtherSeedOthers) {
  FaultSpec s;
  s.odometry.position_noise_m = 0.02;
  s.odometry.dropout_probability = 0.2;
  s.camera.drop_fraction = 0.3;
  s.latency.spike_probability = 0.3;
  s.latency.spike_s = 0.2;
  s.gusts.speed_mps = 2.0;
  auto trace = [&](std::uint64_t seed) {
    FaultInjector f(s, seed);
    std::vector<double> v;
    for (int i = 0; i < 200; ++i) {
      VehicleState out;
      v.push_back(f.odometry(0.2 * i, truth_at(1.0), out) ? out.T_W_B.p_W.x() : -1.0);
      v.push_back(f.drop_frame());
      v.push_back(f.latency_spike_s());
      v.push_back(f.disturbance(0.2 * i).force_W.x());
    }
    return v;
  };
  EXPECT_EQ(trace(5), trace(5));
  EXPECT_NE(trace(5), trace(6));
  // One fault's draws do not depend on whether another fault is on.
  FaultSpec only_frames;
  only_frames.camera.drop_fraction = 0.3;
  FaultInjector a(s, 9), b(only_frames, 9);
  for (int i = 0; i < 100; ++i) {
    VehicleState out;
    (void)a.odometry(0.2 * i, truth_at(1.0), out);
    ASSERT_EQ(a.drop_frame(), b.drop_frame()) << i;
  }
}

TEST(Faults, DropoutsLastTheirDurationAndFramesDropAtTheirRate) {
  FaultSpec s;
  s.odometry.dropout_probability = 0.1;
  s.odometry.dropout_duration_s = 0.75;
  FaultInjector f(s, 2);
  int dropouts = 0, run = 0;
  for (int i = 0; i < 5000; ++i) {
    const double t = 0.25 * i;  // exact binary fractions: no rounding at the dropout's end
    VehicleState out;
    if (!f.odometry(t, truth_at(1.0), out)) {
      ++run;
    } else if (run > 0) {
      // A dropout of 0.75 s at a 0.25 s cycle loses 3 messages; one can start right after
      // another ends, so a run of lost messages is a whole number of dropouts.
      EXPECT_EQ(run % 3, 0) << "at t = " << t;
      dropouts += run / 3;
      run = 0;
    }
  }
  // Each cycle outside a dropout starts one with p = 0.1: 5000 / (3 + 1 / 0.1) ~ 385.
  EXPECT_GT(dropouts, 300);
  EXPECT_LT(dropouts, 470);
  FaultSpec fr;
  fr.camera.drop_fraction = 0.2;
  FaultInjector g(fr, 2);
  int dropped = 0;
  for (int i = 0; i < 10000; ++i) dropped += g.drop_frame();
  EXPECT_NEAR(dropped / 10000.0, 0.2, 0.015);
}

TEST(Faults, GustsReachTheirPeakAndPushWithTheQuadraticDrag) {
  FaultSpec s;
  s.gusts.speed_mps = 2.0;
  s.gusts.duration_s = 2.0;
  s.gusts.rate_hz = 0.5;
  s.gusts.drag_N_per_mps2 = 0.5;
  FaultInjector f(s, 4);
  double peak = 0.0;
  int gust_steps = 0;
  for (int i = 0; i < 100000; ++i) {  // 100 s at 1 kHz
    const Disturbance d = f.disturbance(1e-3 * i);
    const double w = d.wind_W.norm();
    peak = std::max(peak, w);
    gust_steps += w > 0.0;
    ASSERT_LE(w, 2.0 + 1e-12);
    ASSERT_EQ(d.wind_W.z(), 0.0);  // horizontal
    ASSERT_NEAR((d.force_W - 0.5 * w * d.wind_W).norm(), 0.0, 1e-12);
  }
  EXPECT_GT(peak, 1.999);
  // A gust every 2 s + 2 s on average: about half the time.
  EXPECT_NEAR(gust_steps / 100000.0, 0.5, 0.15);
}

TEST(Faults, ScenarioBlockIsReadAndRangeChecked) {
  const auto s = parse_scenario_yaml(base_text() +
                                         "faults:\n  odometry: {position_noise_m: 0.02, attitude_noise_deg: 1}\n"
                                         "  camera: {drop_fraction: 0.2, delay_s: 0.1}\n  rotor: {index: 3, time_s: 2}\n"
                                         "robustness: {odometry_loss: continue, odometry_timeout_s: 0.5}\n",
                                     "t.yaml", ".");
  EXPECT_EQ(s.faults.odometry.position_noise_m, 0.02);
  EXPECT_EQ(s.faults.camera.drop_fraction, 0.2);
  EXPECT_EQ(s.faults.rotor.rotor, 3);
  EXPECT_TRUE(s.faults.rotor.detected);
  EXPECT_EQ(s.robustness.odometry_loss, OdometryLoss::Continue);
  EXPECT_TRUE(s.robustness.latency_compensation);
  EXPECT_THAT(error_of(base_text() + "faults: {camera: {drop_fraction: 1.5}}\n"),
              HasSubstr("faults.camera.drop_fraction must be in [0, 1], got 1.5"));
  EXPECT_THAT(error_of(base_text() + "faults: {rotor: {index: 8}}\n"), HasSubstr("faults.rotor.index must be < the vehicle's rotor count 8"));
  EXPECT_THAT(error_of(base_text() + "faults: {gusts: {speed_mps: .nan}}\n"), HasSubstr("faults.gusts.speed_mps"));
  EXPECT_THAT(error_of(base_text() + "faults: {odometry: {typo: 1}}\n"), HasSubstr("typo"));
}

TEST(Faults, ALostRotorIsRedistributedAndTheVehicleTurnsToAnAttitudeItCanHoverIn) {
  const auto rotors = omnicopter_rotors();
  ThrustAllocator a(rotors);
  const double weight = 3.0 * 9.81;
  // Intact: level hover, with margin.
  EXPECT_EQ(fault_tolerant_up_B(a, 3.0, 9.81), Vec3::UnitZ());
  ASSERT_TRUE(a.disable_rotor(0));
  EXPECT_FALSE(a.disable_rotor(8));
  std::array<double, 8> f{};
  Wrench level;
  level.force_B = Vec3(0, 0, weight);
  // 7 fixed unidirectional rotors: level hover is no longer possible (the physics, not a bug).
  const AllocationResult r = a.allocate(level, f);
  EXPECT_TRUE(r.saturated);
  EXPECT_GT(r.residual_norm, 5.0);
  EXPECT_EQ(f[0], 0.0);  // the lost rotor gets nothing
  // The fault-tolerant attitude: hover with 1.1 x the weight, exactly, rotor 0 at 0.
  const Vec3 up = fault_tolerant_up_B(a, 3.0, 9.81);
  EXPECT_NEAR(up.norm(), 1.0, 1e-12);
  EXPECT_LT(up.z(), 1.0);
  Wrench tilted;
  tilted.force_B = 1.1 * weight * up;
  const AllocationResult t = a.allocate(tilted, f);
  EXPECT_FALSE(t.saturated);
  EXPECT_LT(t.residual_norm, 1e-6);
  EXPECT_EQ(f[0], 0.0);
  // The command keeps the planner's linear velocity and turns the body toward it.
  Twist c;
  c.v_B = Vec3(0.3, 0, 0);
  c.omega_B = Vec3(0.2, 0.1, 0.4);
  const Twist ft = fault_tolerant_command(c, Quat::Identity(), up, 3.0);
  EXPECT_EQ(ft.v_B, c.v_B);
  EXPECT_NEAR((ft.omega_B - (Vec3(0, 0, 0.4) + 3.0 * up.cross(Vec3::UnitZ()))).norm(), 0.0, 1e-12);
  EXPECT_NEAR(fault_tolerant_command(c, Quat::FromTwoVectors(up, Vec3::UnitZ()), up, 3.0).omega_B.cross(up).norm(), 0.0, 1e-9);
}

TEST(Faults, AFailedRotorStopsAtOnceDetectedOrNot) {
  for (bool detected : {true, false}) {
    RotorActuator act(omnicopter_rotors());
    Wrench hover;
    hover.force_B = Vec3(0, 0, 3.0 * 9.81);
    act.reset(hover);
    int k0 = 0;  // a rotor that carries thrust at hover
    while (k0 < 8 && !(act.rotor_thrusts_N()[static_cast<std::size_t>(k0)] > 1.0)) ++k0;
    ASSERT_LT(k0, 8);
    const auto i0 = static_cast<std::size_t>(k0);
    ASSERT_TRUE(act.fail_rotor(k0, detected));
    EXPECT_FALSE(act.fail_rotor(-1, detected));
    EXPECT_TRUE(act.rotor_failed(k0));
    EXPECT_EQ(act.rotor_thrusts_N()[i0], 0.0);  // at once
    for (int k = 0; k < 50; ++k) (void)act.apply(hover, 1e-3);
    EXPECT_EQ(act.rotor_thrusts_N()[i0], 0.0);
    // Detected: the allocation no longer commands it; undetected: it still does.
    if (detected) EXPECT_EQ(act.rotor_commands_N()[i0], 0.0);
    else EXPECT_GT(act.rotor_commands_N()[i0], 0.0);
  }
  BoxWrenchActuator box;
  EXPECT_FALSE(box.fail_rotor(0, true));
}
}  // namespace OMNIDWA_UNITY_ID
