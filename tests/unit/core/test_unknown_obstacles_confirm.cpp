// Issue 15: phantom-obstacle rejection in O_u (UnknownObstacleParams::confirm_frames,
// confirm_window_s): a voxel enters O_u only once enough frames observed it.
#include <gtest/gtest.h>

#include <random>

#include "omnidwa/unknown_obstacles.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

UnknownObstacleParams confirming(int frames, ObstacleMemory memory) {
  UnknownObstacleParams p;
  p.memory = memory;
  p.confirm_frames = frames;
  p.confirm_window_s = 0.5;
  return p;
}

const Vec3 kA(1.05, 0.05, 0.05), kB(2.05, 0.05, 0.05);

}  // namespace

// The default is one frame (the paper): at 2 a moving threat's voxels move on before they are
// confirmed (safety/corridor_threat_twice, docs/reliability.md); the fault scenarios set 2.
TEST(UnknownObstacleConfirm, DefaultIsOneFrameAndRangesAreChecked) {
  const UnknownObstacleParams p;
  EXPECT_EQ(p.confirm_frames, 1);
  EXPECT_TRUE(p.validate().empty());
  UnknownObstacleParams bad;
  bad.confirm_frames = 0;
  bad.confirm_window_s = 0.0;
  const auto e = bad.validate();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NE(e[0].find("confirm_frames"), std::string::npos) << e[0];
  EXPECT_NE(e[1].find("confirm_window_s"), std::string::npos) << e[1];
}

TEST(UnknownObstacleConfirm, ASingleFrameIsACandidateTheSecondConfirms) {
  for (ObstacleMemory memory : {ObstacleMemory::Ttl, ObstacleMemory::Raycast}) {
    SCOPED_TRACE(memory == ObstacleMemory::Ttl ? "ttl" : "raycast");
    UnknownObstacleMap map(confirming(2, memory));
    const auto rev0 = map.revision();
    map.integrate({kA}, Vec3::Zero(), 0.0, nullptr);
    // Stored as a candidate, invisible to the planner; no query rebuild.
    EXPECT_EQ(map.voxels().size(), 1u);
    EXPECT_EQ(map.voxels()[0].hits, 1);
    EXPECT_FALSE(map.confirmed(map.voxels()[0]));
    EXPECT_EQ(map.size(), 0u);
    EXPECT_TRUE(map.empty());
    EXPECT_TRUE(map.points().empty());
    EXPECT_FALSE(map.query().any_closer_than(kA, 0.01));
    EXPECT_EQ(map.revision(), rev0);
    // The second frame observing the same voxel confirms it.
    const auto& s = map.integrate({kA, kB}, Vec3::Zero(), 0.1, nullptr);
    EXPECT_EQ(s.confirmed, 1u);
    EXPECT_EQ(s.inserted, 1u);  // kB: a new candidate
    ASSERT_EQ(map.size(), 1u);
    EXPECT_EQ(map.points()[0], kA);
    EXPECT_TRUE(map.query().any_closer_than(kA, 0.01));
    EXPECT_FALSE(map.query().any_closer_than(kB, 0.01));
    EXPECT_GT(map.revision(), rev0);
    EXPECT_EQ(map.voxels().size(), 2u);
  }
}

TEST(UnknownObstacleConfirm, ACandidateNotConfirmedInItsWindowIsDropped) {
  UnknownObstacleMap map(confirming(2, ObstacleMemory::Raycast));
  map.integrate({kA}, Vec3::Zero(), 0.0, nullptr);
  ASSERT_EQ(map.voxels().size(), 1u);
  EXPECT_EQ(map.expire(0.49), 0u);
  EXPECT_EQ(map.voxels().size(), 1u);
  EXPECT_EQ(map.expire(0.5), 0u);  // dropped, but it was never in O_u: not counted
  EXPECT_TRUE(map.voxels().empty());
  // Seen again after its window: a new candidacy (one frame), not a confirmation.
  map.integrate({kA}, Vec3::Zero(), 0.6, nullptr);
  const auto& s = map.integrate({kB}, Vec3::Zero(), 1.2, nullptr);  // kA's window (0.6 + 0.5) is over
  EXPECT_EQ(s.unconfirmed_dropped, 1u);
  EXPECT_EQ(map.size(), 0u);
  // Confirmed voxels are not subject to the window (Raycast keeps them).
  map.integrate({kB}, Vec3::Zero(), 1.3, nullptr);
  ASSERT_EQ(map.size(), 1u);
  EXPECT_EQ(map.expire(10.0), 0u);
  EXPECT_EQ(map.size(), 1u);
}

TEST(UnknownObstacleConfirm, OneFrameIsThePaper) {
  // confirm_frames 1: every frame voxel is in O_u at once, as without the option.
  UnknownObstacleMap map(confirming(1, ObstacleMemory::Ttl));
  map.integrate({kA}, Vec3::Zero(), 0.0, nullptr);
  ASSERT_EQ(map.size(), 1u);
  EXPECT_EQ(map.points()[0], kA);
}

TEST(UnknownObstacleConfirm, NoiseOutliersAreRejectedARealSurfaceIsNot) {
  // 20 frames of a surface (a 0.5 m square of points at x = 2) plus 20 random outliers per
  // frame scattered in a 4 m cube: with one frame O_u holds every outlier voxel; with two
  // frames it holds the surface and (almost) no outlier.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  UnknownObstacleMap paper(confirming(1, ObstacleMemory::Ttl)), confirm(confirming(2, ObstacleMemory::Ttl));
  std::vector<Vec3> surface;
  for (int j = 0; j < 5; ++j)
    for (int k = 0; k < 5; ++k) surface.push_back(Vec3(2.05, 0.05 + 0.1 * j, 1.05 + 0.1 * k));
  for (int f = 0; f < 20; ++f) {
    std::vector<Vec3> cloud = surface;
    for (int n = 0; n < 20; ++n) cloud.push_back(Vec3(3.0 + 0.5 * u(rng), u(rng), 1.5 + u(rng)));
    const double t = 0.1 * f;
    paper.integrate(cloud, Vec3(0, 0, 1.5), t, nullptr);
    confirm.integrate(cloud, Vec3(0, 0, 1.5), t, nullptr);
    paper.expire(t);
    confirm.expire(t);
  }
  std::size_t paper_outliers = 0, confirm_outliers = 0;
  for (const Vec3& p : paper.points()) paper_outliers += p.x() > 2.2;
  for (const Vec3& p : confirm.points()) confirm_outliers += p.x() > 2.2;
  EXPECT_GT(paper_outliers, 200u);  // 2 s of TTL: ~20 frames x 20 outliers
  EXPECT_LE(confirm_outliers, 2u);
  std::size_t confirmed_surface = 0;
  for (const Vec3& p : confirm.points()) confirmed_surface += p.x() < 2.2;
  EXPECT_EQ(confirmed_surface, surface.size());
}
}  // namespace OMNIDWA_UNITY_ID
