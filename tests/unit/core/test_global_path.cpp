#include <gtest/gtest.h>

#include "omnidwa/global_path.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {
GlobalPath straight(int n, double step) {
  std::vector<Waypoint> w;
  for (int i = 0; i < n; ++i) w.push_back({Vec3(step * i, 0, 1), Quat::Identity()});
  return GlobalPath(w);
}
}  // namespace

TEST(GlobalPath, RejectsBadWaypoints) {
  EXPECT_THROW(GlobalPath(std::vector<Waypoint>{}), std::invalid_argument);
  EXPECT_THROW(GlobalPath({{Vec3(0, std::nan(""), 0), Quat::Identity()}}), std::invalid_argument);
  try {
    GlobalPath({{Vec3::Zero(), Quat::Identity()}, {Vec3(1, 0, 0), Quat(2, 0, 0, 0)}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("waypoint 1"), std::string::npos);
  }
}

TEST(GlobalPath, ArcLengthInterpolationAndSlerp) {
  const Quat q1(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
  GlobalPath p({{Vec3(0, 0, 0), Quat::Identity()}, {Vec3(2, 0, 0), q1}, {Vec3(2, 2, 0), q1}});
  EXPECT_DOUBLE_EQ(p.length(), 4.0);
  const Waypoint m = p.at_arc_length(1.0);
  EXPECT_LT((m.p_W - Vec3(1, 0, 0)).norm(), 1e-15);
  // Halfway through the first segment: half of the 90 deg turn = 45 deg about z.
  EXPECT_NEAR(rotation_angle(m.q_W_B, Quat(Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()))), 0.0, 1e-12);
  EXPECT_LT((p.at_arc_length(3.0).p_W - Vec3(2, 1, 0)).norm(), 1e-15);
  EXPECT_LT((p.at_arc_length(99.0).p_W - Vec3(2, 2, 0)).norm(), 1e-15);  // clamped
}

TEST(PathTracker, LocalGoalAndLookahead) {
  const GlobalPath p = straight(21, 0.2);  // x = 0 .. 4
  PathTracker t(&p, {.goal_distance_m = 1.0, .lookahead_waypoints = 5});
  t.update(Vec3(0.5, 0.3, 1.0));
  EXPECT_NEAR(t.progress_m(), 0.5, 1e-12);
  EXPECT_NEAR(t.cross_track_m(), 0.3, 1e-12);
  EXPECT_LT((t.local_goal().p_W - Vec3(1.5, 0, 1)).norm(), 1e-12);
  // progress 0.5 lies on segment 2 (0.4 .. 0.6): look-ahead waypoint 2 + 1 + 5 = 8 at x = 1.6.
  EXPECT_EQ(t.progress_segment(), 2u);
  EXPECT_LT((t.lookahead_point() - Vec3(1.6, 0, 1)).norm(), 1e-12);
}

TEST(PathTracker, ProgressIsMonotonic) {
  const GlobalPath p = straight(21, 0.2);
  PathTracker t(&p, {});
  t.update(Vec3(2.0, 0, 1));
  t.update(Vec3(1.0, 0, 1));  // moved back
  EXPECT_NEAR(t.progress_m(), 2.0, 1e-12);
}

TEST(PathTracker, HairpinDoesNotJump) {
  // Out along y = 0 to x = 3, then back along y = 0.3: the legs are 0.3 m apart.
  std::vector<Waypoint> w;
  for (int i = 0; i <= 30; ++i) w.push_back({Vec3(0.1 * i, 0, 0), Quat::Identity()});
  for (int i = 30; i >= 0; --i) w.push_back({Vec3(0.1 * i, 0.3, 0), Quat::Identity()});
  const GlobalPath p(w);
  PathTracker t(&p, {.search_ahead_m = 1.5});
  t.update(Vec3(0.5, 0.0, 0));
  // The vehicle drifts to y = 0.25, nearer the return leg (0.05) than the outbound leg
  // (0.25); the return leg at x = 0.6 is arc length ~5.7 ahead, far beyond search_ahead.
  t.update(Vec3(0.6, 0.25, 0));
  EXPECT_NEAR(t.progress_m(), 0.6, 1e-9);
  EXPECT_NEAR(t.cross_track_m(), 0.25, 1e-9);
}

TEST(PathTracker, SelfIntersectionDoesNotJump) {
  // A figure "alpha": along +x through the origin, loop around, cross the origin again
  // heading +y. At the crossing the tracker must stay on the first pass.
  std::vector<Waypoint> w;
  for (int i = -10; i <= 10; ++i) w.push_back({Vec3(0.1 * i, 0, 0), Quat::Identity()});
  for (int i = 1; i <= 20; ++i) w.push_back({Vec3(1.0, 0.1 * i, 0), Quat::Identity()});
  for (int i = 9; i >= -10; --i) w.push_back({Vec3(0.1 * i, 2.0, 0), Quat::Identity()});
  for (int i = 19; i >= -10; --i) w.push_back({Vec3(-1.0 + 1.0, 0.1 * i, 0), Quat::Identity()});
  const GlobalPath p(w);
  PathTracker t(&p, {});
  t.update(Vec3(-0.5, 0, 0));
  t.update(Vec3(0.0, 0.0, 0));
  EXPECT_NEAR(t.progress_m(), 1.0, 1e-9);  // first pass of the origin, not the second
}

TEST(PathTracker, GoalReachedNeedsPositionAndOrientation) {
  const GlobalPath p = straight(11, 0.2);  // ends at (2, 0, 1), identity
  PathTracker t(&p, {.goal_tolerance_m = 0.1, .goal_tolerance_rad = 0.1});
  Pose at_end{Vec3(1.95, 0, 1), Quat::Identity()};
  t.update(Vec3(1.0, 0, 1));
  t.update(at_end.p_W);
  EXPECT_TRUE(t.goal_reached(at_end));
  Pose turned{at_end.p_W, Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ()))};
  EXPECT_FALSE(t.goal_reached(turned));
  Pose far{Vec3(1.7, 0, 1), Quat::Identity()};
  EXPECT_FALSE(t.goal_reached(far));
}
}  // namespace OMNIDWA_UNITY_ID
