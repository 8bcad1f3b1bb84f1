// Bad inputs at the core library's boundaries (docs/reliability.md): each is refused where it
// enters, with a message naming the problem, instead of giving a silently wrong answer.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "omnidwa/cost_weights.hpp"
#include "omnidwa/distance_field.hpp"
#include "omnidwa/mesh_sampling.hpp"
#include "omnidwa/local_map.hpp"
#include "omnidwa/obstacle_map.hpp"
#include "omnidwa/evasion.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa/threat_memory.hpp"
#include "omnidwa_test_vehicle.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;
using ::testing::HasSubstr;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<Vec3> cloud_with(const Vec3& bad, std::size_t at) {
  std::mt19937_64 rng(7);
  std::vector<Vec3> pts;
  for (int i = 0; i < 200; ++i) pts.push_back(test::random_vec(rng, -2, 2));
  pts[at] = bad;
  return pts;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

}  // namespace

// Issue #15, silent result 1: one NaN in the cloud broke the KD-tree (a third of the hits
// missed against brute force). Now every backend refuses it, naming the point.
TEST(BadInputs, KdTreeMapRefusesNonFinitePoints) {
  EXPECT_THAT(error_of([] { KdTreeMap m(cloud_with(Vec3(kNan, 0, 0), 17)); }),
              HasSubstr("KdTreeMap: obstacle point 17 of 200 is not finite: (nan, 0, 0)"));
  EXPECT_THAT(error_of([] { KdTreeMap m(cloud_with(Vec3(0, -kInf, 0), 3)); }), HasSubstr("point 3 of 200"));
  EXPECT_THAT(error_of([] { KdTreeMap m(cloud_with(Vec3(0, 0, 1e300), 5)); }), HasSubstr("beyond the largest coordinate"));
  EXPECT_NO_THROW(KdTreeMap m(cloud_with(Vec3(0, 0, 1e9), 5)));
}

TEST(BadInputs, FieldBackedMapRefusesNonFinitePointsAndCentre) {
  DistanceFieldParams p;
  p.half_extent_m = 1.0;
  EXPECT_THAT(error_of([&] { FieldBackedMap m(cloud_with(Vec3(kNan, 0, 0), 0), Vec3::Zero(), p); }),
              HasSubstr("not finite"));
  EXPECT_THAT(error_of([&] { FieldBackedMap m(cloud_with(Vec3(1, 0, 0), 0), Vec3(kNan, 0, 0), p); }),
              HasSubstr("DistanceField: centre (nan, 0, 0)"));
}

TEST(BadInputs, LocalMapRefusesNonFinitePointsAndIgnoresANonFiniteCentre) {
  EXPECT_THAT(error_of([] { LocalMap m(cloud_with(Vec3(0, kNan, 0), 42), LocalMapParams{}); }),
              HasSubstr("LocalMap: obstacle point 42 of 200 is not finite"));
  LocalMapParams params;
  params.background = false;
  LocalMap m(cloud_with(Vec3(0.5, 0, 0), 0), params);
  ASSERT_TRUE(m.update(Vec3::Zero()));
  const std::size_t local_points = m.local().size();
  EXPECT_FALSE(m.update(Vec3(kNan, 0, 0)));  // nothing moves
  EXPECT_EQ(m.center_W(), Vec3::Zero());
  EXPECT_EQ(m.local().size(), local_points);
  EXPECT_THROW(m.rebuild(Vec3(0, 0, kInf)), std::invalid_argument);
}

// The map budget counts what densify() would produce without storing it.
TEST(BadInputs, DensifiedPointCountMatchesDensifyAndStopsAtTheLimit) {
  TriangleMesh m;
  m.vertices_W = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0.3)};
  m.triangles = {{0, 1, 2}, {1, 3, 2}};
  // densify() returns the distinct points; count them with duplicates by densifying each
  // triangle alone: every final sub-triangle has three vertices.
  const std::size_t n = densified_point_count(m, 0.1, std::numeric_limits<std::size_t>::max());
  EXPECT_EQ(n % 3, 0u);
  EXPECT_GT(n, densify(m, 0.1).size());  // shared vertices are counted once per sub-triangle
  EXPECT_EQ(densified_point_count(m, 0.1, 100), 101u);  // stopped early
  // A 1e6 m triangle would need ~1e15 points: the count stops at the limit at once.
  TriangleMesh huge;
  huge.vertices_W = {Vec3(0, 0, 0), Vec3(1e6, 0, 0), Vec3(0, 1e6, 0)};
  huge.triangles = {{0, 1, 2}};
  EXPECT_EQ(densified_point_count(huge, 0.05, 1000000), 1000001u);
}

TEST(BadInputs, AllZeroWeightsAreRefused) {
  CostWeights w{0, 0, 0, 0, 0, 0};
  const auto p = w.validate("planner.weights.standard");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_THAT(p[0], HasSubstr("planner.weights.standard: every weight is 0"));
  w.look = 1e-3;
  EXPECT_TRUE(w.validate("w").empty());
  w.look = 1e10;  // beyond the range
  EXPECT_THAT(w.validate("w").at(0), HasSubstr("w.look must be in [0, 1e+09], got 1e+10"));
}

// A caller's own DistanceQuery (here the unchecked oracle) with a NaN point: plan() answers
// InvalidInput and a zero command instead of planning against a broken set (never throws).
TEST(BadInputs, PlanRefusesNonFiniteObstaclePoints) {
  Planner planner(test::omnicopter(), PlannerConfig{});
  std::vector<Waypoint> w;
  for (int i = 0; i <= 20; ++i) w.push_back({Vec3(0.1 * i, 0, 1.5), Quat::Identity()});
  const GlobalPath path(std::move(w));
  VehicleState s;
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  s.twist_B.v_B = Vec3(0.3, 0, 0);
  const BruteForceMap bad(cloud_with(Vec3(kNan, 0, 0), 9));
  const BruteForceMap good(cloud_with(Vec3(5, 5, 5), 9));
  Rng rng(1);
  for (const bool as_unknown : {false, true}) {
    Obstacles o;
    (as_unknown ? o.unknown : o.static_map) = &bad;
    PlanResult r;
    EXPECT_NO_THROW(r = planner.plan(s, path, o, rng));
    EXPECT_EQ(r.status, PlanStatus::InvalidInput);
    EXPECT_THAT(r.message, HasSubstr("point 9 of 200 is not finite"));
    EXPECT_EQ(r.command.v_B, Vec3::Zero());
    EXPECT_EQ(r.command.omega_B, Vec3::Zero());
  }
  Obstacles ok;
  ok.static_map = &good;
  EXPECT_NE(planner.plan(s, path, ok, rng).status, PlanStatus::InvalidInput);
}

// Found by fuzz_cloud_threat: a threat with a huge radius (or speed) overflowed the avoidance
// volume's point counts (float-to-int UB, then a gigantic allocation). Now such a message is
// invalid (bounded radius, speed, position) and a valid volume is capped at 2e5 points.
TEST(BadInputs, ThreatVolumeIsBounded) {
  ThreatMessage huge;
  huge.radius_m = 1e300;
  EXPECT_FALSE(huge.is_valid());
  EXPECT_THAT(huge.validate().at(0), HasSubstr("threat.radius_m must be <= 1000, got 1e+300"));
  ThreatMessage fast;
  fast.v_W = Vec3(1e6, 0, 0);
  EXPECT_FALSE(fast.is_valid());
  ThreatMessage far;
  far.p_W = Vec3(0, 0, 1e12);
  EXPECT_FALSE(far.is_valid());

  ThreatMemoryParams p;
  p.local_box_half_extent_m = 1000;
  ThreatMemory memory(p);
  ThreatMessage big;  // the largest valid one: 1000 m radius, 1000 m/s
  big.radius_m = kMaxThreatRadius_m;
  big.v_W = Vec3(kMaxThreatSpeed_mps, 0, 0);
  big.id = 1;
  std::vector<ThreatMessage> out;
  memory.update(0.0, {big}, Vec3::Zero(), out);
  ASSERT_EQ(memory.size(), 1u);
  std::vector<Vec3> volume;
  memory.volume_points(0.0, 3.0, volume);
  EXPECT_GT(volume.size(), 0u);
  EXPECT_LE(volume.size(), 200000u);
}
}  // namespace OMNIDWA_UNITY_ID
