// Issue 15: the simulator's fault injection (faults.hpp): the generators, their seeding, the
// `faults:` block, and the lost rotor in the thrust allocation.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "omnidwa/io/yaml_util.hpp"
#include "omnidwa/sim/actuators.hpp"
#include "omnidwa/sim/faults.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa/sim/omnicopter.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa/sim/vehicle_sim.hpp"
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
  // The fault-tolerant mode's settings (rotor loss).
  const auto r = parse_scenario_yaml(base_text() + "faults: {rotor: {index: 0, attitude: min_tilt, turn_rate_deg_s: 90, "
                                                   "torque_priority: 3, planner_reference: false}}\n",
                                     "t.yaml", ".");
  EXPECT_EQ(r.faults.rotor.attitude, FaultTolerantAttitude::MinTilt);
  EXPECT_EQ(r.faults.rotor.turn_rate_deg_s, 90.0);
  EXPECT_EQ(r.faults.rotor.torque_priority, 3.0);
  EXPECT_FALSE(r.faults.rotor.planner_reference);
  EXPECT_EQ(s.faults.rotor.attitude, FaultTolerantAttitude::MaxMargin);  // the defaults
  EXPECT_TRUE(s.faults.rotor.planner_reference);
  EXPECT_THAT(error_of(base_text() + "faults: {rotor: {attitude: sideways}}\n"), HasSubstr("faults.rotor.attitude"));
  EXPECT_THAT(error_of(base_text() + "faults: {rotor: {turn_rate_deg_s: -1}}\n"),
              HasSubstr("faults.rotor.turn_rate_deg_s must be in [0, 720], got -1"));
  EXPECT_THAT(error_of(base_text() + "faults: {rotor: {vertical_priority: 0.5}}\n"), HasSubstr("faults.rotor.vertical_priority"));
  EXPECT_THAT(error_of(base_text() + "faults: {rotor: {camera_elevation_max_deg: 91}}\n"),
              HasSubstr("faults.rotor.camera_elevation_max_deg"));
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

// Issue 15, rotor loss: the margin of a wrench is exact (the allocation produces a wrench with
// a positive margin, and none with a negative one), and the max-margin attitude is the best of
// every direction, far better than the smallest hover-capable tilt.
TEST(Faults, TheMaxMarginAttitudeHasTheLargestWrenchMargin) {
  ThrustAllocator a(omnicopter_rotors());
  const double weight = 3.0 * 9.81;
  Wrench level;
  level.force_B = Vec3(0, 0, weight);
  EXPECT_GT(wrench_margin(a, level), 5.0);  // intact: level hover with room
  ASSERT_TRUE(a.disable_rotor(0));
  EXPECT_LT(wrench_margin(a, level), -1.0);  // 7 rotors: not level
  // Exactness against the allocator, on seeded random wrenches (force up to 60 N, torque 6 N m).
  Rng rng(15);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::array<double, 8> f{};
  int inside = 0, outside = 0;
  for (int k = 0; k < 400; ++k) {
    Wrench w;
    w.force_B = 60.0 * Vec3(u(rng), u(rng), u(rng));
    w.torque_B = 6.0 * Vec3(u(rng), u(rng), u(rng));
    const double m = wrench_margin(a, w);
    if (std::abs(m) < 1e-3) continue;
    const AllocationResult r = a.allocate(w, f);
    EXPECT_EQ(r.saturated, m < 0.0) << "margin " << m << " residual " << r.residual_norm;
    (m > 0.0 ? inside : outside) += 1;
  }
  EXPECT_GT(inside, 10);
  EXPECT_GT(outside, 10);
  const Vec3 best = max_margin_up_B(a, 3.0, 9.81);
  const Vec3 min_tilt = fault_tolerant_up_B(a, 3.0, 9.81);
  auto margin_at = [&](const Vec3& up) {
    Wrench h;
    h.force_B = weight * up;
    return wrench_margin(a, h);
  };
  const double m_best = margin_at(best);
  EXPECT_NEAR(best.norm(), 1.0, 1e-12);
  EXPECT_NEAR(std::acos(best.z()) * 180.0 / kPi, 118.6, 0.3);  // docs/reliability.md "Rotor loss"
  EXPECT_NEAR(m_best, 15.62, 0.02);
  EXPECT_LT(margin_at(min_tilt), 0.1);  // round 2's attitude: hover, but barely
  for (int k = 0; k < 2000; ++k) {  // no direction is better by more than the 2 deg grid allows
    const Vec3 d = Vec3(u(rng), u(rng), u(rng));
    if (d.norm() < 0.1 || d.norm() > 1.0) continue;
    EXPECT_LE(margin_at(d.normalized()), m_best + 0.05);
  }
  // The attitude holds the weight exactly, rotor 0 at 0.
  Wrench hover;
  hover.force_B = weight * best;
  EXPECT_FALSE(a.allocate(hover, f).saturated);
  EXPECT_EQ(f[0], 0.0);
  // Rotor 1 out: the best attitude points the forward camera (body x) 54 deg off the horizon;
  // kept within 20 deg the margin is 10 N (still 3.3 m/s^2 in any direction).
  ThrustAllocator b(omnicopter_rotors());
  ASSERT_TRUE(b.disable_rotor(1));
  const Vec3 free_up = max_margin_up_B(b, 3.0, 9.81);
  EXPECT_NEAR(std::abs(std::asin(free_up.x())) * 180.0 / kPi, 54.5, 1.0);
  const Vec3 camera_B = Vec3::UnitX();
  const Vec3 seeing = max_margin_up_B(b, 3.0, 9.81, 0.45, &camera_B, 20.0 * kPi / 180.0);
  EXPECT_LE(std::abs(seeing.x()), std::sin(20.0 * kPi / 180.0) + 1e-12);
  Wrench h1;
  h1.force_B = weight * seeing;
  EXPECT_GT(wrench_margin(b, h1), 9.5);
  // Rotor 0's best is within 20 deg already: the same attitude.
  EXPECT_EQ(max_margin_up_B(a, 3.0, 9.81, 0.45, &camera_B, 20.0 * kPi / 180.0), best);
}

// With a rotor out, the allocation's weights decide what an infeasible wrench costs: more
// torque weight, less torque error; a world-up priority, less vertical force error. Before a
// rotor is out the priority changes nothing.
TEST(Faults, TheAllocationWeighsTorqueAndWorldUpForceWhenARotorIsOut) {
  Wrench w;  // level hover plus a turning torque: infeasible with rotor 0 out
  w.force_B = Vec3(0, 0, 3.0 * 9.81);
  w.torque_B = Vec3(0.5, -0.3, 0.2);
  std::array<double, 8> f0{}, f1{};
  ThrustAllocator intact(omnicopter_rotors()), prioritised(omnicopter_rotors());
  prioritised.set_force_priority(Vec3::UnitZ(), 10.0, 300.0);
  intact.allocate(w, f0);
  prioritised.allocate(w, f1);
  EXPECT_EQ(f0, f1);  // no rotor out: bit for bit the same
  auto errors = [&](double up_weight, double torque_weight) {
    ThrustAllocator a(omnicopter_rotors());
    a.disable_rotor(0);
    a.set_force_priority(Vec3::UnitZ(), up_weight, torque_weight);
    std::array<double, 8> f{};
    a.allocate(w, f);
    const Wrench got = a.wrench(f);
    return std::pair{std::abs(got.force_B.z() - w.force_B.z()), (got.torque_B - w.torque_B).norm()};
  };
  const auto round2 = errors(1.0, ThrustAllocator::kTorquePriority);
  const auto torque_first = errors(1.0, 300.0);
  const auto up_first = errors(10.0, ThrustAllocator::kTorquePriority);
  EXPECT_LT(torque_first.second, 0.1 * round2.second);
  EXPECT_LT(torque_first.second, 1e-3);
  EXPECT_LT(up_first.first, 0.5 * round2.first);
}

// The fault-tolerant mode from a hover at 1.5 m, rotor 0 lost: the defaults turn to the
// max-margin attitude within 1.5 s, losing < 0.2 m of height and drifting < 0.6 m, and then
// hold it; round 2's mode (proportional turn at 7 rad/s^2 to the smallest tilt, torque weight
// 3) loses control of the attitude and falls.
TEST(Faults, TheFaultTolerantTurnKeepsTheVehicleInTheAir) {
  auto fly = [](const RotorFaultSpec& spec, double& min_z, double& drift, double& max_rate) {
    VehicleSimulator v(VehicleSimParams::omnicopter_default());
    RigidBodyState s0;
    s0.T_W_B.p_W = Vec3(0, 0, 1.5);
    v.reset(s0);
    v.advance(0.2);
    EXPECT_TRUE(v.fail_rotor(spec.rotor, true));
    auto mode = RotorFaultResponse::engage(v, spec);
    EXPECT_TRUE(mode.has_value());
    min_z = 1.5, drift = 0.0, max_rate = 0.0;
    double settled_at = -1.0;
    for (int k = 0; k < 2500; ++k) {
      v.set_command(mode->command(Twist{}, v.state()));
      v.advance(1e-3);
      const RigidBodyState& s = v.state();
      min_z = std::min(min_z, s.T_W_B.p_W.z());
      drift = std::max(drift, s.T_W_B.p_W.head<2>().norm());
      max_rate = std::max(max_rate, s.omega_B.norm());
      if (settled_at < 0.0 && mode->settled()) settled_at = v.time_s();
    }
    const Vec3 u = v.state().T_W_B.q_W_B.conjugate() * Vec3::UnitZ();
    return std::pair{settled_at, std::acos(std::clamp(u.dot(mode->up_B()), -1.0, 1.0))};
  };
  RotorFaultSpec spec;
  spec.rotor = 0;
  double min_z, drift, max_rate;
  const auto [settled_at, off] = fly(spec, min_z, drift, max_rate);
  EXPECT_GT(settled_at, 0.0);
  EXPECT_LT(settled_at, 0.2 + 1.5);
  EXPECT_LT(off, 2.0 * kPi / 180.0);
  EXPECT_GT(min_z, 1.3);
  EXPECT_LT(drift, 0.6);
  EXPECT_LT(max_rate, spec.turn_rate_deg_s * kPi / 180.0 + 0.5);
  RotorFaultSpec round2 = spec;
  round2.attitude = FaultTolerantAttitude::MinTilt;
  round2.turn_rate_deg_s = 0.0;
  round2.turn_accel_radps2 = 0.0;
  round2.turn_rate_gain_per_s = 0.0;
  round2.torque_priority = ThrustAllocator::kTorquePriority;
  round2.hold_while_turning = false;
  double min_z2, drift2, max_rate2;
  (void)fly(round2, min_z2, drift2, max_rate2);
  EXPECT_LT(min_z2, 1.0);
  EXPECT_GT(max_rate2, 5.0);  // tumbling
}

// The planner's tilt-envelope reference: a vehicle that holds world up at up_B (118 deg from
// body z) is beyond a 35 deg envelope measured from body z, so only rollouts that turn back
// toward level pass; measured from up_B it is inside, and every chosen pose stays within 35
// deg of it. The reference e_z is the plain envelope bit for bit.
TEST(Faults, ThePlannersTiltEnvelopeIsMeasuredFromTheReference) {
  ThrustAllocator a(omnicopter_rotors());
  a.disable_rotor(0);
  const Vec3 up_B = max_margin_up_B(a, 3.0, 9.81);
  const VehicleModel vehicle = omnicopter::planner_model();
  PlannerConfig cfg;
  cfg.sampler.samples = 400;
  cfg.prune_by_cost_bound = false;  // every rollout evaluated (and counted)
  std::vector<Waypoint> w;
  for (int i = 0; i <= 60; ++i) w.push_back({Vec3(0.1 * i, 0, 1.5), Quat::Identity()});
  const GlobalPath level(w);
  const GlobalPath path = reexpress_path(level, up_B);
  VehicleState s;
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  s.T_W_B.q_W_B = path.waypoints().front().q_W_B;  // the fault-tolerant attitude, heading +x
  ASSERT_NEAR((s.T_W_B.q_W_B * up_B - Vec3::UnitZ()).norm(), 0.0, 1e-12);
  const Vec3 camera_W = s.T_W_B.q_W_B * Vec3::UnitX();  // camera (body x): heading +x, tilted up
  EXPECT_NEAR(camera_W.y(), 0.0, 1e-12);
  EXPECT_GT(camera_W.x(), 0.9);
  Planner plain(vehicle, cfg);
  Rng r0(4);
  const PlanResult p0 = plain.plan(s, path, {}, r0);
  Planner referenced(vehicle, cfg);
  ASSERT_TRUE(referenced.set_tilt_reference_B(2.0 * up_B));  // normalised
  EXPECT_FALSE(referenced.set_tilt_reference_B(Vec3::Zero()));
  EXPECT_FALSE(referenced.set_tilt_reference_B(Vec3(NAN, 0, 1)));
  Rng r1(4);
  const PlanResult p1 = referenced.plan(s, path, {}, r1);
  ASSERT_EQ(p1.status, PlanStatus::Ok);
  EXPECT_GT(p0.counts.rejected_tilt, 4 * p1.counts.rejected_tilt + 100);
  for (const Pose& T : p1.best_rollout)
    EXPECT_LE(std::acos(std::clamp((T.q_W_B * up_B).z(), -1.0, 1.0)), cfg.tilt_max_standard_rad + 1e-12);
  // Body z as the reference: the plain planner's decision, bit for bit.
  VehicleState level_state;
  level_state.T_W_B.p_W = Vec3(0, 0, 1.5);
  Planner a0(vehicle, cfg), a1(vehicle, cfg);
  ASSERT_TRUE(a1.set_tilt_reference_B(Vec3::UnitZ()));
  Rng q0(5), q1(5);
  const PlanResult b0 = a0.plan(level_state, level, {}, q0), b1 = a1.plan(level_state, level, {}, q1);
  EXPECT_EQ(b0.command.v_B, b1.command.v_B);
  EXPECT_EQ(b0.command.omega_B, b1.command.omega_B);
  EXPECT_EQ(b0.counts.rejected_tilt, b1.counts.rejected_tilt);
  a1.clear_tilt_reference();
  EXPECT_EQ(a1.tilt_reference_B(), nullptr);
}
}  // namespace OMNIDWA_UNITY_ID
