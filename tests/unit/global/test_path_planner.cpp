#include <gtest/gtest.h>

#include "omnidwa/global/path_densify.hpp"
#include "omnidwa/global/path_planner.hpp"
#include "omnidwa/global/pose_validity.hpp"
#include "omnidwa_test_vehicle.hpp"

namespace omnidwa::global {
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

// A wall x = 0 across |y| <= 2.5 (z in [0, 3]) with a door at y in [1.2, 2.4] (z in [0.6, 2.4]).
std::vector<Vec3> wall_with_side_door() {
  std::vector<Vec3> p;
  for (double y = -2.5; y <= 2.5 + 1e-9; y += 0.05)
    for (double z = 0; z <= 3 + 1e-9; z += 0.05)
      if (!(y > 1.2 && y < 2.4 && z > 0.6 && z < 2.4)) p.push_back(Vec3(0, y, z));
  return p;
}

GlobalPlannerParams box_params(PlannerKind k) {
  GlobalPlannerParams g;
  g.planner = k;
  g.bounds_lo_W = Vec3(-3, -2.4, 0.5);
  g.bounds_hi_W = Vec3(3, 2.4, 2.5);
  g.time_s = 30;  // the iteration count stops it, not the clock
  return g;
}

class EachPlanner : public ::testing::TestWithParam<PlannerKind> {};

TEST_P(EachPlanner, FindsTheSideDoorDenseValidAndReproducible) {
  const VehicleModel v = test::omnicopter();
  const KdTreeMap map(wall_with_side_door());
  const Pose start{Vec3(-2, 0, 1.5), Quat::Identity()}, goal{Vec3(2, 0, 1.5), Quat::Identity()};
  const auto r = plan_path(v, map, nullptr, start, goal, box_params(GetParam()));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.budget_hit);
  ASSERT_GE(r.waypoints.size(), 2u);
  EXPECT_TRUE(r.waypoints.front().p_W.isApprox(start.p_W));
  EXPECT_TRUE(r.waypoints.back().p_W.isApprox(goal.p_W));
  const PoseValidity pv(v, &map);
  for (std::size_t i = 1; i < r.waypoints.size(); ++i) {
    EXPECT_LE((r.waypoints[i].p_W - r.waypoints[i - 1].p_W).norm(), 0.1 + 1e-9);
    ASSERT_TRUE(pv.motion_valid({r.waypoints[i - 1].p_W, r.waypoints[i - 1].q_W_B}, {r.waypoints[i].p_W, r.waypoints[i].q_W_B},
                                v.inflation_m / 4))
        << "segment " << i << " (checked 4x finer than the planner)";
  }
  // Through the door: some waypoint crosses x = 0 at y within the door.
  bool through = false;
  for (const auto& w : r.waypoints) through = through || (std::abs(w.p_W.x()) < 0.05 && w.p_W.y() > 1.2 && w.p_W.y() < 2.4);
  EXPECT_TRUE(through);
  EXPECT_GT(r.length_m, 4.0 + 1.0);  // longer than the straight line: it goes round
  const auto again = plan_path(v, map, nullptr, start, goal, box_params(GetParam()));
  ASSERT_TRUE(again.ok());
  ASSERT_EQ(again.waypoints.size(), r.waypoints.size());
  for (std::size_t i = 0; i < r.waypoints.size(); ++i) ASSERT_EQ(again.waypoints[i].p_W, r.waypoints[i].p_W) << i;
}

INSTANTIATE_TEST_SUITE_P(Planners, EachPlanner,
                         ::testing::Values(PlannerKind::RrtStar, PlannerKind::InformedRrtStar, PlannerKind::BitStar,
                                           PlannerKind::RrtConnect),
                         [](const auto& i) { return std::string(to_string(i.param)); });

TEST(PlanPath, NamedErrors) {
  const VehicleModel v = test::omnicopter();
  const KdTreeMap map(wall_with_side_door());
  const auto p = box_params(PlannerKind::BitStar);
  const Pose free_pose{Vec3(-2, 0, 1.5), Quat::Identity()};
  const auto s = plan_path(v, map, nullptr, {Vec3(0.1, 0, 1.5), Quat::Identity()}, free_pose, p);
  EXPECT_EQ(s.status, PlanPathStatus::StartInCollision);
  EXPECT_NE(s.message.find("start (0.100, 0.000, 1.500)"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("sphere "), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("static obstacle point (0.000,"), std::string::npos) << s.message;
  const auto g = plan_path(v, map, nullptr, free_pose, {Vec3(-0.2, 0, 1.5), Quat::Identity()}, p);
  EXPECT_EQ(g.status, PlanPathStatus::GoalInCollision);
  EXPECT_NE(g.message.find("goal (-0.200"), std::string::npos) << g.message;
  const auto o = plan_path(v, map, nullptr, free_pose, {Vec3(9, 0, 1.5), Quat::Identity()}, p);
  EXPECT_EQ(o.status, PlanPathStatus::OutOfBounds);
  // The door is outside a box that stops at |y| <= 1: no path.
  auto narrow = p;
  narrow.bounds_lo_W.y() = -1.0;
  narrow.bounds_hi_W.y() = 1.0;
  narrow.iterations = 1500;
  const auto n = plan_path(v, map, nullptr, free_pose, {Vec3(2, 0, 1.5), Quat::Identity()}, narrow);
  EXPECT_EQ(n.status, PlanPathStatus::NoPath);
  EXPECT_NE(n.message.find("no path found by bitstar"), std::string::npos) << n.message;
  auto bad = p;
  bad.time_s = 0;
  const auto b = plan_path(v, map, nullptr, free_pose, free_pose, bad);
  EXPECT_EQ(b.status, PlanPathStatus::InvalidInput);
  EXPECT_NE(b.message.find("time_s must be > 0, got 0"), std::string::npos) << b.message;
}

TEST(PlanPath, PlannerNames) {
  PlannerKind k{};
  EXPECT_TRUE(parse_planner_kind("informed_rrtstar", &k));
  EXPECT_EQ(k, PlannerKind::InformedRrtStar);
  EXPECT_TRUE(parse_planner_kind("rrtconnect", &k));
  EXPECT_EQ(k, PlannerKind::RrtConnect);
  EXPECT_FALSE(parse_planner_kind("prm", &k));
}

TEST(Densify, SpacingAndEnds) {
  const std::vector<Pose> p{{Vec3(0, 0, 0), Quat::Identity()}, {Vec3(1.05, 0, 0), Quat(Eigen::AngleAxisd(1.0, Vec3::UnitZ()))}};
  const auto w = densify(p, 0.1);
  ASSERT_EQ(w.size(), 12u);  // ceil(1.05 / 0.1) = 11 steps
  EXPECT_TRUE(w.back().p_W.isApprox(p.back().p_W));
  EXPECT_NEAR(w.back().q_W_B.angularDistance(p.back().q_W_B), 0.0, 1e-12);
  EXPECT_NEAR(w[6].q_W_B.angularDistance(p.front().q_W_B), 6.0 / 11.0, 1e-9);  // orientation interpolated
  EXPECT_THROW(densify(p, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace OMNIDWA_UNITY_ID
}  // namespace omnidwa::global
