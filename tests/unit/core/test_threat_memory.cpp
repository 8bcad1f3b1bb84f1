#include <gtest/gtest.h>

#include <cmath>

#include "omnidwa/autonomy_stack.hpp"
#include "omnidwa/threat_memory.hpp"
#include "omnidwa_test_support.hpp"
#include "omnidwa_test_vehicle.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

GlobalPath straight(double x0, double x1) { return test::straight_path(x0, x1); }

ThreatMessage threat(const Vec3& p, const Vec3& v, double stamp, int id, double radius = 0.1) {
  ThreatMessage m;
  m.p_W = p;
  m.v_W = v;
  m.stamp_s = stamp;
  m.radius_m = radius;
  m.id = id;
  return m;
}

VehicleState at(const Vec3& p, const Vec3& v_B = Vec3::Zero()) {
  VehicleState s;
  s.T_W_B.p_W = p;
  s.twist_B.v_B = v_B;
  return s;
}

// A camera at the origin looking along world +x (camera x = -y, y = -z, z = +x), 80 x 60
// pixels, 90 deg wide, 0.2-5 m, every pixel `depth`.
DepthFrame frame_looking_along_x(const Vec3& origin, double depth) {
  DepthFrame f;
  f.camera = {80, 60, 40.0, 40.0, 39.5, 29.5, 0.2, 5.0};
  Eigen::Matrix3d R;
  R.col(0) = Vec3(0, -1, 0);
  R.col(1) = Vec3(0, 0, -1);
  R.col(2) = Vec3(1, 0, 0);
  f.T_W_C = {origin, Quat(R)};
  f.depth_m.assign(f.camera.pixel_count(), depth);
  return f;
}

// A horizontal plane of static points at height z over [-2, 2]^2, 0.05 m apart.
std::vector<Vec3> ceiling(double z) {
  std::vector<Vec3> pts;
  for (int i = -40; i <= 40; ++i)
    for (int j = -40; j <= 40; ++j) pts.push_back(Vec3(0.05 * i, 0.05 * j, z));
  return pts;
}

}  // namespace

TEST(ThreatMemory, KeepsALostThreatWithItsLastMessage) {
  ThreatMemory mem;
  std::vector<ThreatMessage> out;
  const ThreatMessage m = threat(Vec3(2, 0, 1.5), Vec3(0, 1, 0), 0.0, 3);
  mem.update(0.0, {m}, Vec3(0, 0, 1.5), out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(mem.entries()[0].reported);
  // Lost: the source no longer reports it; the memory passes the last message on unchanged
  // (its old stamp: the CPA's latency compensation predicts it at constant velocity).
  mem.update(1.0, {}, Vec3(0, 0, 1.5), out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 3);
  EXPECT_EQ(out[0].p_W, m.p_W);
  EXPECT_EQ(out[0].stamp_s, 0.0);
  EXPECT_FALSE(mem.entries()[0].reported);
  EXPECT_EQ(predicted_position(out[0], 1.0), Vec3(2, 1, 1.5));
  // Re-reported: the new message replaces it; reported ones come first, remembered after.
  const ThreatMessage other = threat(Vec3(-2, 0, 1.5), Vec3(0, 0, 0), 1.1, 9);
  mem.update(1.1, {other}, Vec3(0, 0, 1.5), out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].id, 9);
  EXPECT_EQ(out[1].id, 3);
  // Messages without an id are passed on, not remembered.
  mem.update(1.2, {threat(Vec3(1, 1, 1), Vec3::Zero(), 1.2, -1)}, Vec3(0, 0, 1.5), out);
  EXPECT_EQ(out.size(), 3u);
  mem.update(1.3, {}, Vec3(0, 0, 1.5), out);
  EXPECT_EQ(out.size(), 2u);
}

TEST(ThreatMemory, DroppedWhenItsPredictionLeavesTheLocalBox) {
  ThreatMemoryParams p;
  p.local_box_half_extent_m = 5.0;
  ThreatMemory mem(p);
  std::vector<ThreatMessage> out;
  mem.update(0.0, {threat(Vec3(1, 0, 1.5), Vec3(2, 0, 0), 0.0, 1)}, Vec3(0, 0, 1.5), out);
  mem.update(1.9, {}, Vec3(0, 0, 1.5), out);  // predicted x = 4.8: inside
  EXPECT_EQ(out.size(), 1u);
  mem.update(2.1, {}, Vec3(0, 0, 1.5), out);  // predicted x = 5.2: outside
  EXPECT_EQ(out.size(), 0u);
  EXPECT_EQ(mem.size(), 0u);
  EXPECT_EQ(mem.dropped_outside(), 1u);
}

TEST(ThreatMemory, DroppedWhenAFrameSeesThroughItsPredictionOnly) {
  ThreatMemory mem;
  std::vector<ThreatMessage> out;
  // Moving +y at 0.5 m/s from (2, -0.5, 0): predicted at (2, 0, 0) at t = 1.
  mem.update(0.0, {threat(Vec3(2, -0.5, 0), Vec3(0, 0.5, 0), 0.0, 4, 0.2)}, Vec3::Zero(), out);
  // Still reported: never dropped by a frame.
  EXPECT_EQ(mem.observe(frame_looking_along_x(Vec3::Zero(), DepthFrame::kNoReturn), 1.0), 0u);
  mem.update(0.5, {}, Vec3::Zero(), out);
  // Occluded (a surface at 1 m, in front of the prediction): kept.
  EXPECT_EQ(mem.observe(frame_looking_along_x(Vec3::Zero(), 1.0), 1.0), 0u);
  // No information (dropout): kept.
  EXPECT_EQ(mem.observe(frame_looking_along_x(Vec3::Zero(), DepthFrame::kNoInfo), 1.0), 0u);
  // Out of view (the camera looks the other way): kept.
  DepthFrame away = frame_looking_along_x(Vec3::Zero(), DepthFrame::kNoReturn);
  away.T_W_C.q_W_B = Quat(Eigen::AngleAxisd(kPi, Vec3::UnitZ())) * away.T_W_C.q_W_B;
  EXPECT_EQ(mem.observe(away, 1.0), 0u);
  // A surface just behind the predicted sphere but within the margin: kept.
  EXPECT_EQ(mem.observe(frame_looking_along_x(Vec3::Zero(), 2.0 + 0.25 + 0.05), 1.0), 0u);
  EXPECT_EQ(mem.size(), 1u);
  // Seen through (a wall at 4 m behind it, or nothing within range): gone.
  EXPECT_EQ(mem.observe(frame_looking_along_x(Vec3::Zero(), 4.0), 1.0), 1u);
  EXPECT_EQ(mem.size(), 0u);
  EXPECT_EQ(mem.dropped_gone(), 1u);
}

TEST(ThreatMemory, SupersededByAReportedThreatAtItsPrediction) {
  ThreatMemory mem;
  std::vector<ThreatMessage> out;
  mem.update(0.0, {threat(Vec3(2, 0, 1.5), Vec3(1, 0, 0), 0.0, 1)}, Vec3::Zero(), out);
  mem.update(1.0, {threat(Vec3(3.05, 0, 1.5), Vec3(1, 0, 0), 1.0, 2)}, Vec3::Zero(), out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 2);
  EXPECT_EQ(mem.dropped_superseded(), 1u);
}

TEST(ThreatMemory, VolumeIsTheShellOfThePredictedSweep) {
  ThreatMemoryParams p;
  p.volume_margin_m = 0.05;
  p.point_spacing_m = 0.1;
  ThreatMemory mem(p);
  std::vector<ThreatMessage> out;
  mem.update(0.0, {threat(Vec3(1, 0, 0), Vec3(1, 0, 0), 0.0, 1, 0.25)}, Vec3::Zero(), out);
  std::vector<Vec3> pts;
  mem.volume_points(0.5, 1.0, pts);  // centre from (1.5, 0, 0) to (2.5, 0, 0)
  ASSERT_GT(pts.size(), 100u);
  const double R = 0.3;
  double min_x = 1e9, max_x = -1e9;
  for (const Vec3& q : pts) {
    // Each point is on the swept sphere's surface: no nearer the centre segment than R (up to
    // the waist between two sample spheres 0.1 m apart: R - sqrt(R^2 - 0.05^2)).
    const double x = std::clamp(q.x(), 1.5, 2.5);
    EXPECT_GE((q - Vec3(x, 0, 0)).norm(), R - 0.005);  // the waist between two samples
    min_x = std::min(min_x, q.x()), max_x = std::max(max_x, q.x());
  }
  EXPECT_NEAR(min_x, 1.5 - R, 0.02);
  EXPECT_NEAR(max_x, 2.5 + R, 0.02);
  // No gap wider than the spacing on the capsule's cylinder (the line y = R, z = 0).
  for (double x = 1.6; x < 2.4; x += 0.05) {
    double best = 1e9;
    for (const Vec3& q : pts) best = std::min(best, (q - Vec3(x, R, 0)).norm());
    EXPECT_LT(best, 0.1) << x;
  }
}

TEST(ThreatMemory, InvalidParamsAreNamed) {
  SupervisorParams sp;
  sp.memory.point_spacing_m = 0.0;
  sp.memory.local_box_half_extent_m = -1.0;
  const auto p = sp.validate();
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NE(p[0].find("supervisor.memory.local_box_half_extent_m"), std::string::npos) << p[0];
  EXPECT_NE(p[1].find("supervisor.memory.point_spacing_m"), std::string::npos) << p[1];
}

TEST(ThreatMemory, StackKeepsALostThreatAndTheReturnToThePathAvoidsIt) {
  // The vehicle flies +x at 1 m/s; a threat 1.7 m ahead flies +x at 1 m/s as well (no risk:
  // v_rel = 0). Then the source loses it.
  auto run = [](bool memory) {
    AutonomyStackConfig cfg;
    cfg.vehicle = test::omnicopter();
    cfg.planner.sampler.samples = 300;
    cfg.planner.prune_by_cost_bound = false;  // every rollout's validity is decided (counted)
    cfg.threat_source = ThreatSource::Artificial;
    cfg.supervisor.threat_memory = memory;
    auto stack = std::make_unique<AutonomyStack>(cfg, std::vector<Vec3>{Vec3(50, 50, 0)}, LocalMapParams{}, 1);
    EXPECT_TRUE(stack->problems().empty());
    stack->set_path(straight(0, 10));
    stack->on_threats({threat(Vec3(1.7, 0, 1.5), Vec3(1, 0, 0), 0.0, 5, 0.25)});
    stack->plan(0.0, at(Vec3(0, 0, 1.5), Vec3(1, 0, 0)));
    stack->on_threats({});  // lost (e.g. it left the camera's view)
    return stack;
  };
  auto with = run(true), without = run(false);
  const VehicleState s = at(Vec3(0.1, 0, 1.5), Vec3(1, 0, 0));
  const CycleRecord& c = with->plan(0.1, s);
  EXPECT_EQ(c.threats, 1u);  // remembered, handed to the supervisor
  EXPECT_EQ(c.out.state, SupervisorState::FollowPath);
  ASSERT_TRUE(c.out.planned);
  ASSERT_EQ(c.out.plan.status, PlanStatus::Ok);
  ASSERT_NE(with->planner_unknown_with_threats(), nullptr);
  EXPECT_GT(c.out.plan.counts.rejected_unknown, 0u);  // rollouts into the predicted sweep
  EXPECT_EQ(c.out.plan.mode, PlannerMode::Standard);  // the volume is not O_u for eq. 9
  // The chosen rollout keeps out of the threat's avoidance volume (eq. 1 over it).
  const CollisionChecker checker(test::omnicopter());
  for (const Pose& P : c.out.plan.best_rollout) EXPECT_FALSE(checker.pose_collides(P, *with->planner_unknown_with_threats()));
  const CycleRecord& d = without->plan(0.1, s);
  EXPECT_EQ(d.threats, 0u);
  EXPECT_EQ(d.out.plan.counts.rejected_unknown, 0u);
  EXPECT_EQ(without->planner_unknown_with_threats(), nullptr);
  // Forgotten once its prediction leaves the local box (5 m ahead of the vehicle).
  EXPECT_EQ(with->plan(5.0, at(Vec3(0.1, 0, 1.5))).threats, 0u);
  EXPECT_EQ(with->planner_unknown_with_threats(), nullptr);
}

TEST(ThreatMemory, StackDropsAThreatAFrameSeesGone) {
  AutonomyStackConfig cfg;
  cfg.vehicle = test::omnicopter();
  cfg.planner.sampler.samples = 100;
  cfg.threat_source = ThreatSource::Artificial;
  cfg.supervisor.threat_memory = true;
  AutonomyStack stack(cfg, std::vector<Vec3>{Vec3(50, 50, 0)}, LocalMapParams{}, 1);
  stack.set_path(straight(0, 10));
  stack.on_threats({threat(Vec3(3, -0.5, 1.5), Vec3(0, 0.5, 0), 0.0, 5, 0.2)});
  stack.plan(0.0, at(Vec3(0, 0, 1.5)));
  stack.on_threats({});
  EXPECT_EQ(stack.plan(0.1, at(Vec3(0, 0, 1.5))).threats, 1u);
  stack.on_depth_frame(1.0, frame_looking_along_x(Vec3(0, 0, 1.5), DepthFrame::kNoReturn));
  EXPECT_EQ(stack.threat_memory().size(), 0u);
  EXPECT_EQ(stack.plan(1.1, at(Vec3(0, 0, 1.5))).threats, 0u);
}

namespace {

// The supervisor test's threat: id 7 at the vehicle + (0.3, 2, 0), flying -y at 4 m/s:
// t_cpa 0.5 s, d_miss 0.3 m: risk; e_opt = +z (climb). From + (-0.3, 2, 0): e_opt = -z.
const Vec3 kHover(0, 0, 1.5);

}  // namespace

TEST(ThreatMemory, SecondEvasionOfTheSameThreatMayNotUndoTheFirst) {
  auto run = [](bool memory, bool present_in_between) {
    SupervisorParams sp;
    sp.threat_memory = memory;
    PlannerConfig pc;
    pc.sampler.samples = 100;
    Supervisor sup(test::omnicopter(), pc, test::paper_evasion(), sp);
    const GlobalPath path = straight(0, 10);
    Obstacles obs;
    Rng rng(3);
    VehicleState s = at(kHover);
    auto out = sup.step(0.0, s, path, obs, {threat(kHover + Vec3(0.3, 2, 0), Vec3(0, -4, 0), 0.0, 7)}, rng);
    EXPECT_EQ(out.state, SupervisorState::Evade);
    EXPECT_NEAR((out.evasion.direction_W - Vec3::UnitZ()).norm(), 0.0, 1e-12);
    if (!present_in_between) sup.step(0.5, s, path, obs, {}, rng);  // the threat left the set
    else sup.step(0.5, s, path, obs, {threat(kHover + Vec3(0.3, 0, 0), Vec3(0, -4, 0), 0.5, 7)}, rng);
    // The manoeuvre ends; the same threat is at risk again, now from the other side.
    return sup.step(1.0, s, path, obs, {threat(kHover + Vec3(-0.3, 2, 0), Vec3(0, -4, 0), 1.0, 7)}, rng);
  };
  const SupervisorOutput paper = run(false, true);
  ASSERT_TRUE(paper.evasion_evaluated);
  EXPECT_EQ(paper.evasion.chosen, 0);
  EXPECT_NEAR((paper.evasion.direction_W + Vec3::UnitZ()).norm(), 0.0, 1e-12);  // descends: undoes the climb

  const SupervisorOutput kept = run(true, true);
  ASSERT_TRUE(kept.evasion_evaluated);
  EXPECT_EQ(kept.state, SupervisorState::Evade);
  EXPECT_EQ(kept.evasion.chosen, 3);  // +90 deg: horizontal, the first admissible candidate
  EXPECT_GE(kept.evasion.direction_W.z(), -1e-9);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(kept.evasion.candidates[static_cast<std::size_t>(k)].undoes_previous) << k;
    EXPECT_FALSE(kept.evasion.candidates[static_cast<std::size_t>(k)].collision_free) << k;
  }
  EXPECT_FALSE(kept.evasion.candidates[3].undoes_previous);

  // Once the threat left the threat set, the rule is forgotten.
  const SupervisorOutput forgot = run(true, false);
  EXPECT_EQ(forgot.evasion.chosen, 0);
}

TEST(ThreatMemory, EvasionCandidatesRejectedByACeilingWithTheirBraking) {
  // Ceiling at 2.6 m: the +z manoeuvre (0 -> 1 m/s in 1 s: +0.5 m, vehicle top +0.341 m)
  // stays below it, the braking after it (+0.5 m) does not.
  EvasionParams ep = test::paper_evasion();
  ep.check_braking = false;
  KdTreeMap ceil_map(ceiling(2.6));
  auto first = [&](bool memory) {
    SupervisorParams sp;
    sp.threat_memory = memory;
    PlannerConfig pc;
    pc.sampler.samples = 100;
    Supervisor sup(test::omnicopter(), pc, ep, sp);
    Obstacles obs{&ceil_map, nullptr};
    Rng rng(3);
    return sup.step(0.0, at(kHover), straight(0, 10), obs, {threat(kHover + Vec3(0.3, 2, 0), Vec3(0, -4, 0), 0.0, 7)},
                    rng);
  };
  EXPECT_EQ(first(false).evasion.chosen, 0);
  const SupervisorOutput m = first(true);
  ASSERT_EQ(m.evasion.status, EvasionPlan::Status::Evade);
  EXPECT_GT(m.evasion.chosen, 0);
  EXPECT_GE(m.evasion.candidates[0].first_colliding_sample, 20);  // in the braking tail

  // Through the stack: the local map (radius 1 m) does not hold the ceiling; the evasion gets
  // the whole static map with threat memory on.
  LocalMapParams lp;
  lp.radius_m = 1.0;
  lp.refresh_distance_m = 0.2;
  lp.background = false;
  lp.backend = StaticBackend::KdTree;
  auto stack_first = [&](bool memory) {
    AutonomyStackConfig cfg;
    cfg.vehicle = test::omnicopter();
    cfg.planner.sampler.samples = 100;
    cfg.threat_source = ThreatSource::Artificial;
    cfg.evasion = test::paper_evasion();
    cfg.supervisor.threat_memory = memory;
    AutonomyStack stack(cfg, ceiling(2.6), lp, 1);
    stack.set_path(straight(0, 10));
    stack.on_threats({threat(kHover + Vec3(0.3, 2, 0), Vec3(0, -4, 0), 0.0, 7)});
    return stack.plan(0.0, at(kHover)).out.evasion;
  };
  const EvasionPlan local = stack_first(false);
  EXPECT_EQ(local.chosen, 0);  // the ceiling 1.1 m above is not in the 1 m local map
  const EvasionPlan whole = stack_first(true);
  ASSERT_EQ(whole.status, EvasionPlan::Status::Evade);
  EXPECT_GT(whole.chosen, 0);
  EXPECT_GE(whole.candidates[0].first_colliding_sample, 0);
}
}  // namespace OMNIDWA_UNITY_ID
