// The planner's safety constraints beyond the paper (issue 13): the tilt envelope and the
// braking rule. Both only remove samples: off, nothing changes; on, every evaluation (plain,
// one-pass, best-first) and every thread count decides exactly alike.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "omnidwa/collision.hpp"
#include "omnidwa_test_planner.hpp"
#include "omnidwa/observed_space.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa_test_support.hpp"
#include "omnidwa_test_vehicle.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

double tilt_of(const Quat& q) {
  return std::acos(std::clamp(1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y()), -1.0, 1.0));
}
double max_tilt(const std::vector<Pose>& rollout) {
  double t = 0.0;
  for (const Pose& p : rollout) t = std::max(t, tilt_of(p.q_W_B));
  return t;
}

// A straight path along x at z = 1.5 whose orientation is rolled by `roll`.
GlobalPath rolled_path(double roll) {
  std::vector<Waypoint> w;
  for (int i = 0; i <= 80; ++i) w.push_back({Vec3(0.1 * i, 0, 1.5), Quat(Eigen::AngleAxisd(roll, Vec3::UnitX()))});
  return GlobalPath(w);
}

GlobalPath wavy_path() {
  std::vector<Waypoint> w;
  for (int i = 0; i <= 80; ++i) {
    const double x = 0.1 * i;
    const double yaw = 0.4 * std::sin(0.5 * x);
    w.push_back({Vec3(x, 0.8 * std::sin(0.6 * x), 1.5 + 0.2 * std::sin(0.3 * x)), Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()))});
  }
  return GlobalPath(w);
}

// The vehicle's camera at pose T_W_B, a 64 x 48 image (90 x 74 deg) every pixel at `depth`.
DepthFrame camera_frame(const VehicleModel& v, const Pose& T_W_B, double depth) {
  DepthFrame f;
  f.camera = {64, 48, 32.0, 32.0, 31.5, 23.5, 0.2, 5.0};
  f.T_W_C = T_W_B.compose(v.camera.T_B_C);
  f.depth_m.assign(f.camera.pixel_count(), depth);
  return f;
}

using test::expect_same_decision;

void expect_counts_add_up(const PlanCounts& c) {
  EXPECT_EQ(c.evaluated,
            c.feasible + c.rejected_static + c.rejected_unknown + c.rejected_tilt + c.rejected_unobserved + c.pruned);
}

int cases(int fallback) {
  if (const char* s = std::getenv("OMNIDWA_PROPERTY_CASES")) return std::max(1, std::atoi(s) / 30);
  return fallback;
}

}  // namespace

TEST(PlannerSafety, DefaultsAreOnAndInvalidValuesAreNamed) {
  const PlannerConfig d;
  EXPECT_NEAR(d.tilt_max_standard_rad, 35.0 * kPi / 180.0, 1e-15);
  EXPECT_NEAR(d.tilt_max_agile_rad, 35.0 * kPi / 180.0, 1e-15);
  EXPECT_TRUE(d.braking_rule);
  EXPECT_TRUE(d.margin_recovery);
  EXPECT_EQ(d.emergency_brake, EmergencyBrake::Stop);
  EXPECT_TRUE(d.validate().empty());
  PlannerConfig c;
  c.tilt_max_standard_rad = -0.1;
  c.tilt_max_agile_rad = 4.0;
  c.braking_latency_s = NAN;
  const auto p = c.validate();
  auto has = [&](const char* what) {
    return std::any_of(p.begin(), p.end(), [&](const std::string& e) { return e.find(what) != std::string::npos; });
  };
  EXPECT_TRUE(has("planner.tilt_max_standard_deg")) << ::testing::PrintToString(p);
  EXPECT_TRUE(has("planner.tilt_max_agile_deg"));
  EXPECT_TRUE(has("planner.braking_latency_s"));
  c = PlannerConfig{};
  c.tilt_max_agile_rad = INFINITY;
  EXPECT_EQ(c.validate().size(), 1u);
  c.tilt_max_agile_rad = kPi;  // the largest: every pose
  EXPECT_TRUE(c.validate().empty());
}

// The goal orientation is rolled 60 deg: unconstrained, the best command rolls as far as the
// window allows (~0.3 rad in H); with a 0.1 rad envelope those rollouts are rejected and
// counted, and the chosen one stays within it, in every evaluation.
TEST(PlannerSafety, TiltEnvelopeRejectsRolloutsBeyondIt) {
  const VehicleModel v = test::omnicopter();
  const GlobalPath path = rolled_path(60.0 * kPi / 180.0);
  VehicleState s;
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  PlannerConfig free_cfg;
  free_cfg.sampler.samples = 600;
  Planner unconstrained(v, free_cfg);
  Rng r0(3);
  const PlanResult a = unconstrained.plan(s, path, {}, r0);
  ASSERT_EQ(a.status, PlanStatus::Ok);
  EXPECT_GT(max_tilt(a.best_rollout), 0.2);
  EXPECT_EQ(a.counts.rejected_tilt, 0u);
  for (int mode = 0; mode < 3; ++mode) {
    PlannerConfig c = free_cfg;
    c.tilt_max_standard_rad = 0.1;
    c.prune_by_cost_bound = mode != 0;
    c.best_first = mode == 2;
    Planner p(v, c);
    Rng r(3);
    const PlanResult b = p.plan(s, path, {}, r);
    ASSERT_EQ(b.status, PlanStatus::Ok) << mode;
    EXPECT_LE(max_tilt(b.best_rollout), 0.1 + 1e-12) << mode;
    EXPECT_GT(b.counts.rejected_tilt, 0u) << mode;
    expect_counts_add_up(b.counts);
  }
  // The Agile envelope applies in Agile mode only (the Standard one is unlimited here).
  PlannerConfig c = free_cfg;
  c.tilt_max_agile_rad = 0.1;
  Planner p(v, c);
  Rng r(3);
  EXPECT_EQ(p.plan(s, path, {}, r).counts.rejected_tilt, 0u);
  BruteForceMap unknown({Vec3(-3, 3, 1.5)});  // far behind: Agile, no collision
  Rng r2(3);
  const PlanResult g = p.plan(s, path, {nullptr, &unknown}, r2);
  ASSERT_EQ(g.mode, PlannerMode::Agile);
  EXPECT_GT(g.counts.rejected_tilt, 0u);
  EXPECT_LE(max_tilt(g.best_rollout), 0.1 + 1e-12);
}

// A start already beyond the envelope: a rollout is admissible if no pose tilts more than the
// start and the end pose tilts less; the chosen command recovers even though the goal asks to
// roll further.
TEST(PlannerSafety, StartBeyondTheEnvelopeAdmitsOnlyRecovery) {
  const VehicleModel v = test::omnicopter();
  const GlobalPath path = rolled_path(0.9);
  VehicleState s;
  s.T_W_B = {Vec3(0, 0, 1.5), Quat(Eigen::AngleAxisd(0.3, Vec3::UnitX()))};
  PlannerConfig c;
  c.sampler.samples = 600;
  c.tilt_max_standard_rad = 0.1;
  Planner p(v, c);
  Rng r(5);
  const PlanResult b = p.plan(s, path, {}, r);
  ASSERT_EQ(b.status, PlanStatus::Ok);
  EXPECT_GT(b.counts.rejected_tilt, 0u);
  EXPECT_LE(max_tilt(b.best_rollout), 0.3 + 1e-9);
  EXPECT_LT(tilt_of(b.best_rollout.back().q_W_B), 0.3 - 1e-9);
  PlannerConfig free_cfg;
  free_cfg.sampler = c.sampler;
  Planner free_p(v, free_cfg);
  Rng r2(5);
  EXPECT_GT(tilt_of(free_p.plan(s, path, {}, r2).best_rollout.back().q_W_B), 0.3);  // unconstrained: rolls on
}

// Unlimited envelope, braking rule configured without an ObservedSpace, or an envelope never
// reached: the same decisions and counts bit for bit as the defaults, in all three evaluations.
TEST(PlannerSafety, OffOrNeverActiveChangesNothing) {
  const VehicleModel v = test::omnicopter();
  const GlobalPath path = wavy_path();
  std::mt19937_64 g(77);
  std::uniform_real_distribution<double> u(0, 1);
  for (int mode = 0; mode < 3; ++mode) {
    PlannerConfig base;
    base.sampler.samples = 300;
    base.prune_by_cost_bound = mode != 0;
    base.best_first = mode == 2;
    PlannerConfig off = base;
    off.braking_rule = true;  // no ObservedSpace passed: off
    PlannerConfig wide = base;
    wide.tilt_max_standard_rad = wide.tilt_max_agile_rad = 3.0;  // never reached from level states
    for (int n = 0; n < cases(20); ++n) {
      VehicleState s;
      s.T_W_B = {Vec3(u(g) * 6, u(g) - 0.5, 1.4), Quat(Eigen::AngleAxisd(u(g) - 0.5, Vec3::UnitZ()))};
      s.twist_B = {Vec3(u(g) * 0.6, 0, 0), Vec3(0, 0, u(g) * 0.4 - 0.2)};
      std::vector<Vec3> stat, unk;
      for (int i = 0; i < 200; ++i) stat.push_back(s.T_W_B.p_W + Vec3(u(g) * 5 - 2.5, u(g) * 5 - 2.5, u(g) * 3 - 1.5));
      if (n % 2) unk.push_back(s.T_W_B.p_W + Vec3(1.5, 0.6, 0));
      KdTreeMap kd(stat);
      BruteForceMap unknown(unk);
      Planner pb(v, base), po(v, off), pw(v, wide);
      Rng r1(n), r2(n), r3(n);
      const auto a = pb.plan(s, path, {&kd, &unknown}, r1);
      const auto b = po.plan(s, path, {&kd, &unknown}, r2);
      const auto c = pw.plan(s, path, {&kd, &unknown}, r3);
      expect_same_decision(a, b, n);
      expect_same_decision(a, c, n);
      for (const auto* x : {&b, &c}) {
        EXPECT_EQ(x->counts.evaluated, a.counts.evaluated);
        EXPECT_EQ(x->counts.feasible, a.counts.feasible);
        EXPECT_EQ(x->counts.pruned, a.counts.pruned);
        EXPECT_EQ(x->counts.rejected_static, a.counts.rejected_static);
        EXPECT_EQ(x->counts.rejected_tilt + x->counts.rejected_unobserved, 0u);
      }
      if (HasFatalFailure()) return;
    }
  }
}

// The camera observed free space only to 1.85 m ahead (every pixel a return there). Flying
// at 1 m/s the window holds vx in [0.8, 1]: the fast commands' stopping segments (end pose +
// v^2 / 2a + v * latency, with the vehicle's reach as depth margin) pass 1.85 m and are
// rejected, the slower ones are accepted; the command chosen is slower than without the rule.
TEST(PlannerSafety, BrakingRuleRejectsCommandsThatCannotStopInObservedSpace) {
  const VehicleModel v = test::omnicopter();
  const GlobalPath path = rolled_path(0.0);
  VehicleState s;
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  s.twist_B.v_B = Vec3(1.0, 0, 0);
  ObservedSpace seen;
  ASSERT_TRUE(seen.add(camera_frame(v, s.T_W_B, 1.85), 0.0));
  PlannerConfig c;
  c.sampler.samples = 600;
  c.braking_rule = true;
  c.record_all_rollouts = true;  // the plain evaluation, every rollout kept
  Planner p(v, c);
  Rng r(1);
  const PlanResult b = p.plan(s, path, {nullptr, nullptr, nullptr, &seen}, r);
  ASSERT_EQ(b.status, PlanStatus::Ok);
  EXPECT_GT(b.counts.rejected_unobserved, 0u);
  EXPECT_GT(b.counts.feasible, 0u);
  expect_counts_add_up(b.counts);
  // Each rollout is feasible iff its stopping segment's points are observed free (the rule
  // recomputed here at its ends; the planner also checks points in between).
  const RolloutRecord rec = p.last_rollouts();
  const double reach = CollisionChecker(v, c.collision).reach_radius();
  double fastest_ok = 0.0, slowest_rejected = 1e9;
  for (std::size_t i = 0; i < rec.total.size(); ++i) {
    const Twist t = rec.twists->get(i);
    const double speed = t.v_B.norm();
    const double a = 1.0;  // every linear limit of the test vehicle
    const double d = speed * speed / (2 * a) + speed * c.braking_latency_s;
    const Pose end = rec.rollouts->end_pose(i);
    const Vec3 stop = end.p_W + end.q_W_B * (t.v_B / speed) * d;
    const bool free = seen.observed_free(end.p_W, reach) && seen.observed_free(stop, reach);
    EXPECT_EQ(rec.rejected_constraint[i] == 2,
              !std::isfinite(rec.total[i]) && rec.first_collision_static[i] < 0 && rec.first_collision_unknown[i] < 0)
        << i;  // no obstacles here: every rejection is the braking rule's
    if (std::isfinite(rec.total[i])) {
      EXPECT_TRUE(free) << i;
      fastest_ok = std::max(fastest_ok, speed);
    } else {
      slowest_rejected = std::min(slowest_rejected, speed);
    }
  }
  EXPECT_GT(fastest_ok, 0.8);
  EXPECT_LT(slowest_rejected, 1.0);
  // Without the rule (or without an ObservedSpace) the planner flies faster.
  PlannerConfig off = c;
  off.braking_rule = false;
  Planner q(v, off);
  Rng r2(1);
  const PlanResult f = q.plan(s, path, {nullptr, nullptr, nullptr, &seen}, r2);
  EXPECT_GT(f.command.v_B.norm(), b.command.v_B.norm());
  Planner q2(v, c);
  Rng r3(1);
  expect_same_decision(f, q2.plan(s, path, {}, r3), 0);
}

// Nothing observed at all: hovering (a command of speed ~0, here the current twist in slot 0)
// is still admissible, and so is a slow command whose rollout end and stopping segment stay
// within the vehicle's own reach of where it is (space the body occupies now); moving at
// speed, nothing is, and the planner brakes.
TEST(PlannerSafety, HoverIsAlwaysAdmissible) {
  const VehicleModel v = test::omnicopter();
  const GlobalPath path = rolled_path(0.0);
  ObservedSpace nothing;
  PlannerConfig c;
  c.sampler.samples = 300;
  c.braking_rule = true;
  for (int mode = 0; mode < 3; ++mode) {
    c.prune_by_cost_bound = mode != 0;
    c.best_first = mode == 2;
    Planner p(v, c);
    VehicleState s;
    s.T_W_B.p_W = Vec3(0, 0, 1.5);
    Rng r(2);
    const PlanResult h = p.plan(s, path, {nullptr, nullptr, nullptr, &nothing}, r);
    ASSERT_EQ(h.status, PlanStatus::Ok) << mode;
    const double reach = CollisionChecker(v, c.collision).reach_radius();
    EXPECT_LE(h.command.v_B.norm() * c.horizon_s, reach + 1e-9) << mode;  // its end stays within reach
    expect_counts_add_up(h.counts);
    s.twist_B.v_B = Vec3(1.0, 0, 0);
    p.reset();
    const PlanResult m = p.plan(s, path, {nullptr, nullptr, nullptr, &nothing}, r);
    EXPECT_EQ(m.status, PlanStatus::NoFeasibleTrajectory) << mode;
    EXPECT_EQ(m.counts.rejected_unobserved, m.counts.evaluated - m.counts.pruned) << mode;
  }
}

// Random worlds with both constraints on (a 0.15 rad envelope, some starts beyond it; an
// observed space from a frame with returns, no-returns and holes): best-first, one-pass and
// plain evaluations decide exactly alike, and 1 and 2 threads give the same results and counts.
TEST(PlannerSafety, EvaluationsAndThreadCountsAgreeWithTheConstraintsOn) {
  const VehicleModel v = test::omnicopter();
  const GlobalPath path = wavy_path();
  std::mt19937_64 g(2025);
  std::uniform_real_distribution<double> u(0, 1);
  PlannerConfig fast;
  fast.sampler.samples = 600;
  fast.tilt_max_standard_rad = fast.tilt_max_agile_rad = 0.15;
  fast.braking_rule = true;
  PlannerConfig plain = fast;
  plain.prune_by_cost_bound = false;
  PlannerConfig chunked = fast;
  chunked.best_first = false;
  PlannerConfig two = fast;
  two.threads = 2;
  PlannerConfig chunked_two = chunked;
  chunked_two.threads = 2;
  std::size_t tilt = 0, unobserved = 0, ok = 0;
  const int n_cases = cases(60);
  for (int n = 0; n < n_cases; ++n) {
    VehicleState s;
    const double roll = n % 3 == 0 ? 0.25 * (u(g) - 0.5) * 2 : 0.0;
    s.T_W_B = {Vec3(u(g) * 6, u(g) - 0.5, 1.3 + 0.4 * u(g)),
               Quat(Eigen::AngleAxisd(u(g) - 0.5, Vec3::UnitZ())) * Quat(Eigen::AngleAxisd(roll, Vec3::UnitX()))};
    s.twist_B = {Vec3(u(g) * 0.9, u(g) * 0.2 - 0.1, 0), Vec3(u(g) * 0.4 - 0.2, 0, u(g) * 0.4 - 0.2)};
    std::vector<Vec3> stat, unk;
    const int ns = static_cast<int>(u(g) * 300);
    for (int i = 0; i < ns; ++i) stat.push_back(s.T_W_B.p_W + Vec3(u(g) * 5 - 2.5, u(g) * 5 - 2.5, u(g) * 3 - 1.5));
    if (n % 2)
      for (int i = 0; i < 20; ++i) unk.push_back(s.T_W_B.p_W + Vec3(1.5, 0.6, 0) + 0.3 * Vec3(u(g), u(g), u(g)));
    KdTreeMap kd(stat);
    BruteForceMap unknown(unk);
    DepthFrame f = camera_frame(v, s.T_W_B, DepthFrame::kNoReturn);
    for (double& d : f.depth_m) {
      const double x = u(g);
      d = x < 0.1 ? DepthFrame::kNoInfo : x < 0.4 ? 1.0 + 3.0 * u(g) : DepthFrame::kNoReturn;
    }
    ObservedSpace seen;
    ASSERT_TRUE(seen.add(f, 0.0));
    const Obstacles obs{&kd, &unknown, nullptr, &seen};
    Planner pf(v, fast), pp(v, plain), pc(v, chunked), pt(v, two), pct(v, chunked_two);
    Rng r1(n), r2(n), r3(n), r4(n), r5(n);
    for (int cycle = 0; cycle < 2; ++cycle) {
      const auto a = pf.plan(s, path, obs, r1);
      const auto b = pp.plan(s, path, obs, r2);
      const auto c = pc.plan(s, path, obs, r3);
      const auto d = pt.plan(s, path, obs, r4);
      const auto e = pct.plan(s, path, obs, r5);
      expect_same_decision(a, b, n);
      expect_same_decision(a, c, n);
      expect_same_decision(a, d, n);
      expect_same_decision(c, e, n);
      if (HasFatalFailure()) return;
      for (const auto* x : {&a, &b, &c, &d, &e}) expect_counts_add_up(x->counts);
      EXPECT_EQ(b.counts.pruned, 0u);
      // Thread counts: the same counts too.
      EXPECT_EQ(a.counts.rejected_tilt, d.counts.rejected_tilt);
      EXPECT_EQ(a.counts.rejected_unobserved, d.counts.rejected_unobserved);
      EXPECT_EQ(a.counts.pruned, d.counts.pruned);
      EXPECT_EQ(c.counts.rejected_tilt, e.counts.rejected_tilt);
      EXPECT_EQ(c.counts.pruned, e.counts.pruned);
      tilt += b.counts.rejected_tilt;
      unobserved += b.counts.rejected_unobserved;
      if (a.status == PlanStatus::Ok) {
        ++ok;
        const double start_tilt = tilt_of(s.T_W_B.q_W_B);
        EXPECT_LE(max_tilt(a.best_rollout), std::max(0.15, start_tilt) + 1e-9) << n;
      }
      s.T_W_B = a.status == PlanStatus::Ok ? a.best_rollout[1] : s.T_W_B;
      s.twist_B = a.command;
    }
  }
  // Not trivial: both constraints rejected samples, and a good part of the 2 n_cases cycles
  // found a command (the rest brake: nothing they could do stops in observed space).
  EXPECT_GT(tilt, static_cast<std::size_t>(n_cases) * 10);
  EXPECT_GT(unobserved, static_cast<std::size_t>(n_cases) * 10);
  EXPECT_GT(ok, static_cast<std::size_t>(n_cases) / 2);
}

// The vehicle file's airframe limit (Limits::tilt_max_rad) bounds both modes when it is tighter
// than the planner's envelope, and when the planner's is unlimited.
TEST(PlannerSafety, VehicleTiltLimitBoundsBothModesWhenTighter) {
  VehicleModel v = test::omnicopter();
  const GlobalPath path = rolled_path(60.0 * kPi / 180.0);
  VehicleState s;
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  PlannerConfig c;
  c.sampler.samples = 600;
  c.tilt_max_standard_rad = 0.0;  // unlimited by the planner
  c.tilt_max_agile_rad = 0.5;
  v.limits.tilt_max_rad = 0.1;
  Planner p(v, c);
  Rng r(3);
  const PlanResult a = p.plan(s, path, {}, r);
  ASSERT_EQ(a.status, PlanStatus::Ok);
  EXPECT_GT(a.counts.rejected_tilt, 0u);
  EXPECT_LE(max_tilt(a.best_rollout), 0.1 + 1e-12);
  BruteForceMap unknown({Vec3(-3, 3, 1.5)});  // Agile
  Rng r2(3);
  const PlanResult g = p.plan(s, path, {nullptr, &unknown}, r2);
  ASSERT_EQ(g.mode, PlannerMode::Agile);
  EXPECT_LE(max_tilt(g.best_rollout), 0.1 + 1e-12);
  // A looser airframe limit changes nothing against a tighter planner envelope.
  v.limits.tilt_max_rad = 1.0;
  c.tilt_max_standard_rad = 0.1;
  Planner q(v, c), q_ref(test::omnicopter(), c);
  Rng r3(3), r4(3);
  expect_same_decision(q.plan(s, path, {}, r3), q_ref.plan(s, path, {}, r4), 0);
}
}  // namespace OMNIDWA_UNITY_ID
