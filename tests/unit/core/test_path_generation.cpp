#include <gtest/gtest.h>

#include "omnidwa/path_generation.hpp"

#include <string>
#include <vector>

using namespace omnidwa;
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {

TEST(PathGeneration, StraightLineSpacingAndEnds) {
  const auto p = make_spline_path({Vec3(0, 0, 1), Vec3(2, 0, 1)}, {.step_m = 0.1});
  // 2 m at 0.1 m: 20 segments, 21 waypoints, ends exactly at the control points.
  ASSERT_EQ(p.size(), 21u);
  EXPECT_LT((p.waypoints().front().p_W - Vec3(0, 0, 1)).norm(), 1e-12);
  EXPECT_LT((p.waypoints().back().p_W - Vec3(2, 0, 1)).norm(), 1e-12);
  EXPECT_NEAR(p.length(), 2.0, 1e-9);
  for (const auto& w : p.waypoints()) EXPECT_NEAR(rotation_angle(w.q_W_B, Quat::Identity()), 0.0, 1e-12);
}

TEST(PathGeneration, CurvePassesThroughControlPointsWithTangentYawAndRoll) {
  PathGenerationParams g;
  g.step_m = 0.05;
  g.roll_rad = {0.0, 0.4, 0.0};
  const auto p = make_spline_path({Vec3(0, 0, 1), Vec3(2, 1, 1), Vec3(4, 0, 1)}, g);
  // Spacing: every segment is <= step (arc-length resampling of a fine polyline).
  for (std::size_t i = 1; i < p.size(); ++i)
    EXPECT_LE((p.waypoints()[i].p_W - p.waypoints()[i - 1].p_W).norm(), 0.05 + 1e-9);
  // The middle control point lies on the path (within one step).
  double best = 1e9;
  for (const auto& w : p.waypoints()) best = std::min(best, (w.p_W - Vec3(2, 1, 1)).norm());
  EXPECT_LT(best, 0.05);
  // At the apex (2, 1) the tangent is along +x: yaw ~0 and roll ~0.4 rad.
  for (const auto& w : p.waypoints())
    if ((w.p_W - Vec3(2, 1, 1)).norm() < 0.03) {
      const Vec3 x = w.q_W_B * Vec3::UnitX();
      EXPECT_NEAR(std::atan2(x.y(), x.x()), 0.0, 0.05);
      const Vec3 yb = w.q_W_B * Vec3::UnitY();
      EXPECT_NEAR(std::asin(yb.z()), 0.4, 0.05);
    }
}

TEST(PathGeneration, RejectsBadInput) {
  EXPECT_THROW(make_spline_path({Vec3::Zero()}, {}), std::invalid_argument);
  EXPECT_THROW(make_spline_path({Vec3::Zero(), Vec3::Zero()}, {}), std::invalid_argument);
  EXPECT_THROW(make_spline_path({Vec3::Zero(), Vec3(1, 0, 0)}, {.step_m = 0}), std::invalid_argument);
  PathGenerationParams g;
  g.roll_rad = {0.1};
  EXPECT_THROW(make_spline_path({Vec3::Zero(), Vec3(1, 0, 0)}, g), std::invalid_argument);
}

// Found by fuzz_scenario_yaml (round 2 session 5): a finite but huge control point overflowed
// the arc length to NaN and the waypoint count's cast to int was undefined. Both bounds are
// named errors now; a 1 km path still builds.
TEST(PathGeneration, HugeControlPointsAndWaypointCountsAreNamedErrors) {
  auto error_of = [](const std::vector<Vec3>& cp, double step) {
    PathGenerationParams g;
    g.step_m = step;
    try {
      make_spline_path(cp, g);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of({Vec3(1, 0, 7.7e33), Vec3(4, 0.85, 1.5), Vec3(7, 0, 1.5)}, 0.1)
                .find("control point 0 has a coordinate beyond 1e6 m"),
            std::string::npos);
  EXPECT_NE(error_of({Vec3::Zero(), Vec3(5e5, 0, 0), Vec3(1e6, 0, 0)}, 0.01).find("more than 1e7 waypoints"), std::string::npos);
  EXPECT_EQ(error_of({Vec3::Zero(), Vec3(500, 0, 0), Vec3(1000, 0, 0)}, 0.1), "");
}
}  // namespace OMNIDWA_UNITY_ID
