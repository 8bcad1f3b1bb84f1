// check_path: clearance of the inflated sphere model along a global path (omnidwa check-path).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "omnidwa/io/json.hpp"
#include "omnidwa/sim/path_check.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;
using ::testing::HasSubstr;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

VehicleModel two_spheres() {
  VehicleModel v;
  v.spheres = {{Vec3(0.3, 0, 0), 0.2}, {Vec3(-0.3, 0, 0), 0.2}};
  v.inflation_m = 0.05;
  return v;
}

// Brute force over the same poses: min over poses and spheres of |c - o| - r_inf.
double brute_min_clearance(const GlobalPath& path, const VehicleModel& v, const std::vector<Vec3>& pts, double step) {
  double best = std::numeric_limits<double>::infinity();
  for (double s = 0.0;; s += step) {
    const double at = std::min(s, path.length());
    const Waypoint w = path.at_arc_length(at);
    for (std::size_t i = 0; i < v.spheres.size(); ++i)
      for (const auto& o : pts)
        best = std::min(best, (w.p_W + w.q_W_B * v.spheres[i].center_B - o).norm() - v.inflated_radius(i));
    if (at >= path.length()) break;
  }
  return best;
}

}  // namespace

TEST(PathCheck, FirstCollisionAndNarrowestPoint) {
  const GlobalPath path = test::straight_path(0.0, 10.0);  // along +x at z = 1.5
  const VehicleModel v = two_spheres();
  // A point on the path at x = 5.01 (off the 0.05 m pose grid's boundaries): the front sphere
  // (centre 0.3 ahead, r_inf 0.25) is within r_inf for x in (4.46, 4.96), the back one for x in
  // (5.06, 5.56).
  const std::vector<Vec3> pts = {Vec3(5.01, 0.0, 1.5), Vec3(8.0, 2.0, 1.5)};
  const BruteForceMap map(pts);
  const sim::PathCheckResult r = sim::check_path(path, v, map, 0.05);
  EXPECT_EQ(r.poses, 201u);  // 0, 0.05, ..., 10
  ASSERT_TRUE(r.first_collision.has_value());
  EXPECT_FALSE(r.collision_free());
  EXPECT_NEAR(r.first_collision->arc_length_m, 4.5, 1e-9);
  EXPECT_EQ(r.first_collision->sphere, 0u);
  EXPECT_EQ(r.first_collision->obstacle_W, pts[0]);
  EXPECT_LT(r.first_collision->clearance_m, 0.0);
  EXPECT_EQ(r.poses_in_collision, 20u);  // 4.5 .. 4.95 and 5.1 .. 5.55
  ASSERT_TRUE(r.narrowest.has_value());
  EXPECT_NEAR(r.narrowest->clearance_m, 0.01 - 0.25, 1e-9);  // x = 4.7: the front centre 0.01 from it
  EXPECT_NEAR(r.narrowest->clearance_m, brute_min_clearance(path, v, pts, 0.05), 1e-12);
  const io::Json j = io::Json::parse(sim::path_check_json(r).dump(), "check");
  EXPECT_EQ(j.get_int("poses_in_collision"), 20);
  EXPECT_NEAR(j.get_double("first_collision.arc_length_m"), 4.5, 1e-9);
  EXPECT_THAT(sim::describe(*r.first_collision), HasSubstr("s = 4.50 m"));
}

TEST(PathCheck, ClearPathReportsItsNarrowestPoint) {
  const GlobalPath path = test::straight_path(0.0, 4.0);
  const VehicleModel v = two_spheres();
  const std::vector<Vec3> pts = {Vec3(2.0, 0.6, 1.5)};
  const sim::PathCheckResult r = sim::check_path(path, v, BruteForceMap(pts), 0.1);
  EXPECT_TRUE(r.collision_free());
  EXPECT_EQ(r.poses_in_collision, 0u);
  ASSERT_TRUE(r.narrowest.has_value());
  EXPECT_NEAR(r.narrowest->clearance_m, 0.6 - 0.25, 1e-9);
  EXPECT_NEAR(r.narrowest->clearance_m, brute_min_clearance(path, v, pts, 0.1), 1e-12);
  const sim::PathCheckResult empty = sim::check_path(path, v, BruteForceMap({}), 0.1);
  EXPECT_TRUE(empty.collision_free());
  EXPECT_FALSE(empty.narrowest.has_value());
  EXPECT_THROW(sim::check_path(path, v, BruteForceMap(pts), 0.0), std::invalid_argument);
}

// The Gazebo house: its shipped path goes through both doors around the pillar; a straight
// line through the doors hits the pillar at x = 6 (radius 0.2 m).
TEST(PathCheck, GazeboHouse) {
  const auto file = std::filesystem::path(OMNIDWA_SOURCE_DIR) / "scenarios/gazebo/house.yaml";
  test::ScopedTempDir cache;  // the second check reads the map the first one built
  const auto spec = sim::load_scenario(file);
  const auto ok = sim::check_scenario_path(spec, cache.path(), 0.1);
  EXPECT_TRUE(ok.collision_free());
  ASSERT_TRUE(ok.narrowest.has_value());
  EXPECT_GT(ok.narrowest->clearance_m, 0.1);
  const auto straight = sim::load_scenario(file, {"path.spline.control_points=[[0, 0, 1.5], [12, 0, 1.5]]"});
  const auto hit = sim::check_scenario_path(straight, cache.path(), 0.1);
  ASSERT_TRUE(hit.first_collision.has_value());
  const double x = hit.first_collision->T_W_B.p_W.x();
  EXPECT_GT(x, 4.8);  // not at the doors (0.28 m of margin each side)
  EXPECT_LT(x, 6.0);
  EXPECT_GT(hit.first_collision->obstacle_W.x(), 5.6);  // a voxel of the pillar
  EXPECT_LT(hit.first_collision->obstacle_W.x(), 6.4);
}
}  // namespace OMNIDWA_UNITY_ID
