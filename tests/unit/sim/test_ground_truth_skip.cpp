// GroundTruthMonitor: conservative skipping of exact ground-truth checks. Every test runs a
// skipping monitor and an every-step monitor side by side on the same world and the same
// scripted (or closed-loop) trajectory, on simulated time with fixed seeds, and asserts:
// contacts at the same step, the lower bound never above the exact clearance, window minima
// within the stated tolerance, and far fewer exact checks than steps.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "omnidwa/io/yaml_util.hpp"
#include "omnidwa/sim/ground_truth.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa/sim/scenario_runner.hpp"
#include "omnidwa/sim/world.hpp"
#include "small_scenario.hpp"

using namespace omnidwa;
using namespace omnidwa::sim;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

constexpr double kDt = 1e-3;  // 1 kHz, like the scenario runner

GroundTruthSkipParams no_skip() {
  GroundTruthSkipParams p;
  p.enabled = false;
  return p;
}

// Constant body twist in W: p(t) = p0 + v t, q(t) = exp(w t) q0 (a tumbling, drifting body).
struct Scripted {
  Vec3 p0 = Vec3::Zero(), v = Vec3::Zero(), w = Vec3::Zero();
  Quat q0 = Quat::Identity();
  Pose at(double t) const {
    const Vec3 a = w * t;
    const Quat dq = a.norm() > 0 ? Quat(Eigen::AngleAxisd(a.norm(), a.normalized())) : Quat::Identity();
    return {p0 + v * t, (dq * q0).normalized()};
  }
};

struct Comparison {
  std::int64_t steps = 0;
  std::int64_t first_contact_every = -1;  // step of the first contact, every-step checking
  std::int64_t first_contact_skip = -1;   // same, with skipping
  double min_every = 1e300, min_skip = 1e300;
  double max_bound_excess = -1e300;  // max over steps of (lower bound - exact clearance)
  std::int64_t exact_checks = 0;
  // Per window: (every-step minimum, skipping minimum).
  std::vector<std::pair<double, double>> windows;
};

// Flies `pose_at` for up to `duration_s` (stops one step after the first every-step contact),
// advancing the world's time, with windows of `window_steps` steps (0: one window).
Comparison compare(World& world, const std::function<Pose(double)>& pose_at, double duration_s,
                   GroundTruthSkipParams skip = {}, std::int64_t window_steps = 200) {
  GroundTruthMonitor every(BodyGeometry::omnicopter_default(), world, 2.0, no_skip());
  GroundTruthMonitor skipping(BodyGeometry::omnicopter_default(), world, 2.0, skip);
  Comparison c;
  double win_every = 2.0, win_skip = 2.0;
  const auto n = static_cast<std::int64_t>(std::llround(duration_s / kDt));
  for (std::int64_t k = 0; k <= n; ++k) {
    if (window_steps > 0 && k % window_steps == 0 && k > 0) {
      c.windows.emplace_back(win_every, win_skip);
      win_every = win_skip = 2.0;
      every.start_window();
      skipping.start_window();
    }
    const double t = k * kDt;
    world.advance_to(t);
    const Pose T = pose_at(t);
    const GroundTruthStep e = every.update(T);
    const GroundTruthStep s = skipping.update(T);
    EXPECT_TRUE(e.exact);
    ++c.steps;
    c.max_bound_excess = std::max(c.max_bound_excess, s.lower_bound_m - e.result.min_distance_m);
    c.min_every = std::min(c.min_every, e.result.min_distance_m);
    win_every = std::min(win_every, e.result.min_distance_m);
    if (s.exact) {
      // An exact check with skipping is the same computation as without.
      EXPECT_EQ(s.result.contact, e.result.contact) << "step " << k;
      EXPECT_DOUBLE_EQ(s.result.min_distance_m, e.result.min_distance_m) << "step " << k;
      c.min_skip = std::min(c.min_skip, s.result.min_distance_m);
      win_skip = std::min(win_skip, s.result.min_distance_m);
      if (s.result.contact && c.first_contact_skip < 0) c.first_contact_skip = k;
    }
    if (e.result.contact && c.first_contact_every < 0) {
      c.first_contact_every = k;
      break;
    }
  }
  c.windows.emplace_back(win_every, win_skip);
  EXPECT_EQ(every.exact_checks(), c.steps);
  EXPECT_EQ(skipping.updates(), c.steps);
  c.exact_checks = skipping.exact_checks();
  if (c.min_skip > 1e299) c.min_skip = 2.0;
  std::printf("[ skip ] %lld exact checks of %lld steps; min %.6f (every step %.6f); first contact %lld / %lld; bound excess %.3g\n",
              (long long)c.exact_checks, (long long)c.steps, c.min_skip, c.min_every, (long long)c.first_contact_skip,
              (long long)c.first_contact_every, c.max_bound_excess);
  return c;
}

// m_true <= m <= m_true + max(tol_m, fraction * m) (+ round-off).
void expect_within_tolerance(double m_true, double m, const GroundTruthSkipParams& p, const std::string& what) {
  EXPECT_GE(m, m_true - 1e-12) << what;
  EXPECT_LE(m, m_true + std::max(p.tolerance_m, p.tolerance_fraction * m) + 1e-12) << what;
}

TriangleMesh wall_mesh(double x_face) { return make_box(Vec3(x_face + 0.05, 0, 0), Vec3(0.1, 20, 20)); }

}  // namespace

TEST(GroundTruthSkip, ParamsAreValidated) {
  GroundTruthSkipParams p;
  EXPECT_TRUE(p.validate().empty());
  p.tolerance_m = -0.1;
  p.tolerance_fraction = 1.0;
  p.contact_band_m = 0.0;
  p.max_interval_s = std::nan("");
  const auto e = p.validate("simulation.ground_truth_");
  EXPECT_EQ(e.size(), 4u);
  EXPECT_THAT(e[0], ::testing::HasSubstr("simulation.ground_truth_tolerance_m must be finite and >= 0, got -0.1"));
  World w;
  EXPECT_THROW(GroundTruthMonitor(BodyGeometry::omnicopter_default(), w, 2.0, p), std::invalid_argument);
}

TEST(GroundTruthSkip, WallApproachContactAtTheSameStep) {
  // Drifting at 0.6 m/s towards a wall 2 m ahead while tumbling at ~0.9 rad/s (the rotation
  // term of the bound matters), against a mesh wall and a solid box wall.
  Scripted s;
  s.v = Vec3(0.6, 0.1, -0.05);
  s.w = Vec3(0.3, -0.2, 0.8);
  for (const bool mesh : {true, false}) {
    World w;
    if (mesh) w.add_static_mesh(wall_mesh(2.0));
    else w.add_box(Vec3(2.05, 0, 0), Vec3(0.1, 20, 20));
    const Comparison c = compare(w, [&](double t) { return s.at(t); }, 6.0);
    ASSERT_GE(c.first_contact_every, 0) << "the scripted approach must hit the wall";
    EXPECT_EQ(c.first_contact_skip, c.first_contact_every);
    EXPECT_LE(c.max_bound_excess, 1e-9);
    EXPECT_LT(c.exact_checks, c.steps / 3) << "exact " << c.exact_checks << " of " << c.steps;
  }
}

TEST(GroundTruthSkip, MovingObstaclesContactAtTheSameStep) {
  // (a) a sphere launched at 3 m/s from 4 m at t = 1 s towards a slowly moving body;
  // (b) a slab sweeping in from the side at 2 m/s from t = 0.5 s;
  // (c) both, plus a fast sphere that stays far away (it must not spoil the skipping).
  Scripted s;
  s.v = Vec3(0.2, 0, 0);
  s.w = Vec3(0, 0, 0.4);
  for (int variant = 0; variant < 3; ++variant) {
    World w;
    w.add_static_mesh(make_box(Vec3(0, 0, -1.0), Vec3(20, 20, 0.1)));  // a floor 0.95 m below
    if (variant != 1) w.add_moving_sphere(Vec3(4.5, 0.1, 0.05), Vec3(-3, 0, 0), 0.2, 1.0);
    if (variant != 0) w.add_moving_box(Vec3(0.5, 4, 0), Vec3(0, -2, 0), Vec3(0.5, 0.2, 1.0), Quat::Identity(), 0.5);
    if (variant == 2) w.add_moving_sphere(Vec3(-6, -6, 0), Vec3(0, 5, 0), 0.3);  // x = -6: never near
    const Comparison c = compare(w, [&](double t) { return s.at(t); }, 5.0);
    ASSERT_GE(c.first_contact_every, 0) << variant;
    EXPECT_EQ(c.first_contact_skip, c.first_contact_every) << variant;
    EXPECT_LE(c.max_bound_excess, 1e-9) << variant;
    EXPECT_LT(c.exact_checks, c.steps / 2) << variant << ": exact " << c.exact_checks << " of " << c.steps;
  }
}

TEST(GroundTruthSkip, MinClearanceWithinToleranceOnAWeavingFlight) {
  // 30 s weaving between pillars and past a wall and a passing sphere, changing attitude, never
  // touching: every window's (200 steps) minimum and the overall minimum with skipping must
  // be within max(tolerance_m, tolerance_fraction * m) above the every-step value.
  World w;
  // Pillar faces at |y| = 1.05; the body (reach 0.56) weaves within |y| <= 0.35.
  for (int k = 0; k < 6; ++k) w.add_box(Vec3(2.0 + 2.5 * k, (k % 2 ? -1.2 : 1.2), 1.5), Vec3(0.3, 0.3, 3.0));
  w.add_static_mesh(make_box(Vec3(8, -2.3, 1.5), Vec3(20, 0.1, 3)));  // a wall along the flight
  w.add_moving_sphere(Vec3(7, 3, 2.5), Vec3(0, -0.4, 0), 0.25, 6.5);  // above the body at t = 14 s
  auto pose_at = [](double t) {
    const Vec3 p(0.5 * t, 0.35 * std::sin(0.63 * t), 1.5 + 0.3 * std::sin(0.4 * t));
    const Quat q = Quat(Eigen::AngleAxisd(0.6 * std::sin(0.5 * t), Vec3::UnitZ())) *
                   Quat(Eigen::AngleAxisd(0.25 * std::sin(0.9 * t), Vec3::UnitX()));
    return Pose{p, q.normalized()};
  };
  for (const double tol : {0.005, 0.02}) {
    GroundTruthSkipParams p;
    p.tolerance_m = tol;
    const Comparison c = compare(w, pose_at, 30.0, p);
    ASSERT_LT(c.first_contact_every, 0) << "the weaving flight must stay clear";
    ASSERT_LT(c.min_every, 0.3) << "the flight must come close to something";
    EXPECT_LE(c.max_bound_excess, 1e-9);
    expect_within_tolerance(c.min_every, c.min_skip, p, "overall");
    for (std::size_t i = 0; i < c.windows.size(); ++i)
      expect_within_tolerance(c.windows[i].first, c.windows[i].second, p, "window " + std::to_string(i));
    EXPECT_LT(c.exact_checks, c.steps / 4) << "exact " << c.exact_checks << " of " << c.steps;
  }
}

TEST(GroundTruthSkip, FewExactChecksFarFromObstacles) {
  // 10 s across a 30 x 30 x 10 m room (a closed mesh: surfaces, the body inside it is clear),
  // more than the 2 m cap from every wall, translating and rotating.
  World w;
  w.add_static_mesh(make_box(Vec3::Zero(), Vec3(30, 30, 10)));
  Scripted s;
  s.p0 = Vec3(-3, 0, 0);
  s.v = Vec3(0.6, 0.2, 0.0);
  s.w = Vec3(0.1, 0.0, 0.5);
  const Comparison c = compare(w, [&](double t) { return s.at(t); }, 10.0);
  EXPECT_DOUBLE_EQ(c.min_every, 2.0);
  EXPECT_DOUBLE_EQ(c.min_skip, 2.0);
  EXPECT_EQ(c.steps, 10001);
  // The bound falls 0.1 m (the tolerance at the cap) after ~120 steps of this motion.
  EXPECT_LT(c.exact_checks, c.steps / 50) << "exact " << c.exact_checks;
  // Without windows and nearer (0.8 m from a wall, flying along it), still far fewer.
  World near;
  near.add_static_mesh(wall_mesh(1.4));
  Scripted along;
  along.v = Vec3(0, 0.6, 0);
  along.w = Vec3(0, 0, 0.3);
  const Comparison a = compare(near, [&](double t) { return along.at(t); }, 10.0, {}, 0);
  EXPECT_LT(a.exact_checks, a.steps / 20) << "exact " << a.exact_checks;
}

TEST(GroundTruthSkip, MaxIntervalForcesExactChecks) {
  World w;  // empty: the bound alone would never ask for a check of a hovering body
  GroundTruthSkipParams p;
  p.max_interval_s = 0.25;
  GroundTruthMonitor m(BodyGeometry::omnicopter_default(), w, 2.0, p);
  for (int k = 0; k <= 1000; ++k) {
    w.advance_to(k * kDt);
    m.update(Pose{});
  }
  EXPECT_EQ(m.exact_checks(), 5);  // t = 0, 0.25, 0.5, 0.75, 1.0
  // An object added later triggers an exact check at once (and is seen).
  w.add_box(Vec3(0.3, 0, 0), Vec3(0.2, 0.2, 0.2));
  const GroundTruthStep& st = m.update(Pose{});
  EXPECT_TRUE(st.exact);
  EXPECT_TRUE(st.result.contact);
}

TEST(GroundTruthSkip, ClosedLoopSameOutcomeAndClearance) {
  // The small straight flight past an unknown pillar (not in the planner's map, no camera: the
  // planner flies straight by it), then with the pillar on the path (a collision).
  for (const double pillar_y : {0.8, 0.2}) {
    ScenarioSpec spec = test::small_scenario(1.5, 150);
    spec.world.unknown_boxes.push_back({Vec3(0.75, pillar_y, 1.5), Vec3(0.3, 0.3, 3.0), Quat::Identity()});
    spec.perception.blind = true;  // no camera on purpose
    spec.sim.ground_truth.enabled = false;
    const TrialResult every = run_trial(spec, 3);
    spec.sim.ground_truth.enabled = true;
    const TrialResult skip = run_trial(spec, 3);
    EXPECT_EQ(skip.outcome, every.outcome);
    EXPECT_EQ(skip.collisions, every.collisions);
    EXPECT_DOUBLE_EQ(skip.metrics.flight_time_s, every.metrics.flight_time_s);
    EXPECT_DOUBLE_EQ(skip.metrics.distance_m, every.metrics.distance_m);
    ASSERT_EQ(skip.events.size(), every.events.size());
    for (std::size_t i = 0; i < skip.events.size(); ++i) {
      EXPECT_EQ(skip.events[i].what, every.events[i].what);
      EXPECT_DOUBLE_EQ(skip.events[i].time_s, every.events[i].time_s);
    }
    if (pillar_y > 0.5) {
      EXPECT_EQ(every.outcome, Outcome::Success);
      EXPECT_LT(every.metrics.min_clearance_m, 0.2);
      expect_within_tolerance(every.metrics.min_clearance_m, skip.metrics.min_clearance_m, spec.sim.ground_truth,
                              "closed loop");
    } else {
      EXPECT_EQ(every.outcome, Outcome::Collision);
    }
  }
}

TEST(GroundTruthSkip, ScenarioYamlOption) {
  const std::string base = "name: t\nvehicle: " + std::string(OMNIDWA_SOURCE_DIR) +
                           "/vehicles/omnicopter.yaml\npath:\n  waypoints:\n    - {position: [0, 0, 1.5]}\n"
                           "    - {position: [2, 0, 1.5]}\n";
  const auto d = parse_scenario_yaml(base, "t.yaml", ".");
  EXPECT_TRUE(d.sim.ground_truth.enabled);  // on by default
  const auto s = parse_scenario_yaml(base +
                                         "simulation:\n  ground_truth_skip: false\n  ground_truth_tolerance_m: 0.01\n"
                                         "  ground_truth_tolerance_fraction: 0.1\n  ground_truth_contact_band_m: 0.03\n"
                                         "  ground_truth_max_interval_s: 0.1\n",
                                     "t.yaml", ".");
  EXPECT_FALSE(s.sim.ground_truth.enabled);
  EXPECT_DOUBLE_EQ(s.sim.ground_truth.tolerance_m, 0.01);
  EXPECT_DOUBLE_EQ(s.sim.ground_truth.tolerance_fraction, 0.1);
  EXPECT_DOUBLE_EQ(s.sim.ground_truth.contact_band_m, 0.03);
  EXPECT_DOUBLE_EQ(s.sim.ground_truth.max_interval_s, 0.1);
  std::string err;
  try {
    parse_scenario_yaml(base + "simulation:\n  ground_truth_contact_band_m: -1\n", "bad.yaml", ".");
  } catch (const io::ConfigError& e) {
    err = e.what();
  }
  EXPECT_THAT(err, ::testing::HasSubstr("simulation.ground_truth_contact_band_m must be finite and > 0, got -1"));
}
}  // namespace OMNIDWA_UNITY_ID
