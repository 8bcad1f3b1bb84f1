#include <gtest/gtest.h>

#include "omnidwa/path_recovery.hpp"
#include "omnidwa/supervisor.hpp"
#include "omnidwa_test_support.hpp"

namespace omnidwa {
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

// A PathRecovery that records its requests and answers with a fixed detour (or a failure).
struct FakeRecovery final : PathRecovery {
  bool succeed = true;
  double observed_m = 1e9;  // < the detour's length: re-planned at the edge of what was seen
  std::vector<RecoveryRequest> requests;
  std::vector<std::vector<Pose>> trails;  // copies (the request's pointer is valid during the call only)
  RecoveryResult plan_detour(const RecoveryRequest& rq) override {
    requests.push_back(rq);
    trails.push_back(rq.trail != nullptr ? *rq.trail : std::vector<Pose>{});
    RecoveryResult r;
    if (!succeed) {
      r.reason = "no path (fake)";
      return r;
    }
    r.ok = true;
    r.detour = {{rq.T_W_B.p_W, Quat::Identity()}, {rq.T_W_B.p_W + Vec3(0, 1, 0), Quat::Identity()},
                {Vec3(rq.stalled_at_m + 2.0, 0, 1.5), Quat::Identity()}};
    r.rejoin_arc_m = rq.stalled_at_m + 2.0;
    r.observed_m = observed_m;
    r.reason = "fake detour";
    return r;
  }
};

SupervisorOutput following(double progress_m) {
  SupervisorOutput out;
  out.planned = true;
  out.state = SupervisorState::FollowPath;
  out.plan.status = PlanStatus::Ok;
  out.plan.progress_m = progress_m;
  return out;
}

RecoveryParams on() {
  RecoveryParams p;
  p.enabled = true;
  p.trigger_time_s = 2.0;
  p.trigger_progress_m = 0.1;
  return p;
}

TEST(StallRecovery, FreeFlightNeverAsks) {
  const GlobalPath mission = test::straight_path(0, 10);
  StallRecovery r(on());
  r.set_mission(mission);
  FakeRecovery fake;
  GlobalPath followed = mission;
  for (int i = 0; i <= 200; ++i) {  // 0.5 m/s for 20 s at 10 Hz
    auto out = following(0.05 * i);
    EXPECT_FALSE(r.update(0.1 * i, {}, out, &fake, nullptr, nullptr, nullptr, followed));
    EXPECT_TRUE(out.transitions_this_step.empty());
  }
  EXPECT_TRUE(fake.requests.empty());
  EXPECT_EQ(followed.id(), mission.id());
}

TEST(StallRecovery, StallSplicesADetourThenRejoinsTheMission) {
  const GlobalPath mission = test::straight_path(0, 10);
  StallRecovery r(on());
  r.set_mission(mission);
  FakeRecovery fake;
  GlobalPath followed = mission;
  VehicleState s;
  s.T_W_B.p_W = Vec3(3, 0, 1.5);
  bool spliced = false;
  double t = 0;
  for (; t < 5.0 && !spliced; t += 0.1) {
    auto out = following(3.0 + 0.001 * t);  // stuck at s = 3 m
    spliced = r.update(t, s, out, &fake, nullptr, nullptr, nullptr, followed);
    if (spliced) {
      ASSERT_EQ(out.transitions_this_step.size(), 1u);
      EXPECT_EQ(out.transitions_this_step[0].reason, TransitionReason::Detour);
      EXPECT_NE(out.transitions_this_step[0].detail.find("stalled at s=3.00 m"), std::string::npos);
    }
  }
  ASSERT_TRUE(spliced);
  EXPECT_NEAR(t, 2.1, 0.051);  // fired once progress stood still for trigger_time_s
  ASSERT_EQ(fake.requests.size(), 1u);
  EXPECT_EQ(fake.requests[0].attempt, 0);
  EXPECT_NEAR(fake.requests[0].stalled_at_m, 3.0, 0.01);
  EXPECT_NE(followed.id(), mission.id());
  EXPECT_TRUE(followed.waypoints()[1].p_W.isApprox(Vec3(3, 1, 1.5)));  // the detour first
  EXPECT_NEAR(followed.waypoints().back().p_W.x(), 10.0, 1e-9);         // then the mission to its goal
  EXPECT_TRUE(r.following_detour());
  EXPECT_FALSE(r.blocked());
}

TEST(StallRecovery, FailuresEscalateThenBlock) {
  const GlobalPath mission = test::straight_path(0, 10);
  RecoveryParams p = on();
  p.max_attempts = 3;
  StallRecovery r(p);
  r.set_mission(mission);
  FakeRecovery fake;
  fake.succeed = false;
  GlobalPath followed = mission;
  for (double t = 0; t < 3.0; t += 0.1) {
    auto out = following(4.0);
    r.update(t, {}, out, &fake, nullptr, nullptr, nullptr, followed);
  }
  ASSERT_EQ(fake.requests.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(fake.requests[k].attempt, k);  // farther / wider each time
  EXPECT_TRUE(r.blocked());
  EXPECT_NE(r.blocked_reason().find("attempt 3: no path (fake)"), std::string::npos) << r.blocked_reason();
  EXPECT_EQ(followed.id(), mission.id());
}

TEST(StallRecovery, OffOrEvadingDoesNothing) {
  const GlobalPath mission = test::straight_path(0, 10);
  RecoveryParams off_params;
  off_params.enabled = false;  // the paper
  StallRecovery off(off_params);
  off.set_mission(mission);
  StallRecovery r(on());
  r.set_mission(mission);
  FakeRecovery fake;
  GlobalPath followed = mission;
  for (double t = 0; t < 10.0; t += 0.1) {
    auto out = following(1.0);
    off.update(t, {}, out, &fake, nullptr, nullptr, nullptr, followed);
    auto ev = following(1.0);
    ev.state = SupervisorState::Evade;
    ev.planned = false;
    r.update(t, {}, ev, &fake, nullptr, nullptr, nullptr, followed);
  }
  EXPECT_TRUE(fake.requests.empty());
}

// The request carries the flown poses for a retreat: oldest first, kTrailSpacing apart, without
// the current pose, about 2 retreat_max_m long; none with retreat_max_m 0.
TEST(StallRecovery, RequestCarriesTheFlownTrail) {
  const GlobalPath mission = test::straight_path(0, 10);
  for (const double retreat : {3.0, 0.0}) {
    RecoveryParams p = on();
    p.retreat_max_m = retreat;
    StallRecovery r(p);
    r.set_mission(mission);
    FakeRecovery fake;
    GlobalPath followed = mission;
    VehicleState s;
    double t = 0;
    for (int i = 0; i <= 160; ++i, t += 0.1) {  // 0.04 m per step to x = 6.4, then stuck there
      s.T_W_B.p_W = Vec3(0.04 * i, 0, 1.5);
      auto out = following(0.04 * i);
      ASSERT_FALSE(r.update(t, s, out, &fake, nullptr, nullptr, nullptr, followed));
    }
    bool spliced = false;
    for (; t < 30.0 && !spliced; t += 0.1) {
      auto out = following(6.4);
      spliced = r.update(t, s, out, &fake, nullptr, nullptr, nullptr, followed);
    }
    ASSERT_TRUE(spliced);
    ASSERT_EQ(fake.trails.size(), 1u);
    const auto& tr = fake.trails[0];
    if (retreat == 0.0) {
      EXPECT_TRUE(tr.empty());
      continue;
    }
    ASSERT_GE(tr.size(), 20u);
    double len = 0;
    for (std::size_t i = 1; i < tr.size(); ++i) {
      const double d = (tr[i].p_W - tr[i - 1].p_W).norm();
      EXPECT_GE(d, StallRecovery::kTrailSpacing - 1e-9) << i;
      EXPECT_GT(tr[i].p_W.x(), tr[i - 1].p_W.x()) << "oldest first, " << i;
      len += d;
    }
    EXPECT_GT((s.T_W_B.p_W - tr.back().p_W).norm(), 1e-9) << "the current pose is the request's T_W_B, not in the trail";
    EXPECT_LE((s.T_W_B.p_W - tr.back().p_W).norm(), StallRecovery::kTrailSpacing + 1e-9);
    EXPECT_GE(len, 2 * retreat - 0.2);
    EXPECT_LE(len, 2 * retreat + 0.2);
  }
}

// A re-plan at the edge of the observed space is made while the detour progresses: its request
// carries no trail (no retreat), the stall's did.
TEST(StallRecovery, ReplanRequestCarriesNoTrail) {
  const GlobalPath mission = test::straight_path(0, 10);
  StallRecovery r(on());
  r.set_mission(mission);
  FakeRecovery fake;
  fake.observed_m = 0.6;
  GlobalPath followed = mission;
  VehicleState s;
  double t = 0;
  for (int i = 0; i <= 75; ++i, t += 0.1) {
    s.T_W_B.p_W = Vec3(0.04 * i, 0, 1.5);
    auto out = following(0.04 * i);
    ASSERT_FALSE(r.update(t, s, out, &fake, nullptr, nullptr, nullptr, followed));
  }
  bool spliced = false;
  for (; t < 20.0 && !spliced; t += 0.1) {
    auto out = following(3.0);
    spliced = r.update(t, s, out, &fake, nullptr, nullptr, nullptr, followed);
  }
  ASSERT_TRUE(spliced);
  ASSERT_EQ(fake.requests.size(), 1u);
  EXPECT_FALSE(fake.trails[0].empty());
  auto out = following(0.5);  // past the re-plan point max(0.3, 0.1) on the spliced path
  s.T_W_B.p_W = Vec3(3.0, 0.5, 1.5);
  EXPECT_TRUE(r.update(t, s, out, &fake, nullptr, nullptr, nullptr, followed));
  ASSERT_EQ(fake.requests.size(), 2u);
  ASSERT_EQ(out.transitions_this_step.size(), 1u);
  EXPECT_NE(out.transitions_this_step[0].detail.find("re-planned at the edge of the observed space"), std::string::npos);
  EXPECT_TRUE(fake.trails[1].empty());
}

TEST(RecoveryParams, ValidateNamesTheField) {
  RecoveryParams p;
  p.max_attempts = 0;
  const auto e = p.validate();
  ASSERT_FALSE(e.empty());
  EXPECT_NE(e.front().find("recovery.max_attempts"), std::string::npos) << e.front();
}

}  // namespace
}  // namespace OMNIDWA_UNITY_ID
}  // namespace omnidwa
