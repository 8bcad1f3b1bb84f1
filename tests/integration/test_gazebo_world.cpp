// Issue 17: a Gazebo world flown with one scenario file that names the world and a path
// (scenarios/gazebo/house.yaml: our own SDF house with doors, a shelf of boxes and a COLLADA
// crate, a cylinder pillar and a ground plane). Simulated time, fixed seed.
#include <gtest/gtest.h>

#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa/sim/scenario_runner.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {

TEST(GazeboWorld, HouseIsFlownThroughBothDoorsAroundThePillar) {
  const auto spec = sim::load_scenario(std::filesystem::path(OMNIDWA_SOURCE_DIR) / "scenarios/gazebo/house.yaml");
  ASSERT_TRUE(spec.world.sdf.has_value());
  EXPECT_EQ(spec.world.known_meshes.size(), 17u);
  sim::TrialOptions opt;
  opt.out_dir = test::temp_dir("gazebo-house");
  opt.cache_dir = opt.out_dir / "cache";
  const sim::TrialResult r = sim::run_trial(spec, spec.seed, opt);
  EXPECT_EQ(r.outcome, sim::Outcome::Success);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GT(r.metrics.min_clearance_m, 0.0);
  // Through the doors at x = 1.9 and 10.1 (1.8 m wide: 0.28 m of margin on each side of the
  // inflated spheres) to the goal at x = 12: the whole path was flown, not a shortcut.
  EXPECT_GT(r.metrics.distance_m, 11.5);
  EXPECT_LT(r.metrics.cross_track_max_m, 0.3);
  // The map holds the ground plane (16 x 16 m at 0.1 m voxels: ~25,600 voxels) and the house.
  EXPECT_GT(r.static_points, 25'000u);
}
}  // namespace OMNIDWA_UNITY_ID
