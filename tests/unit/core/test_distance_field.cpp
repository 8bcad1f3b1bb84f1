#include <gtest/gtest.h>

#include <random>

#include "omnidwa/collision.hpp"
#include "omnidwa/distance_field.hpp"
#include "omnidwa_test_support.hpp"
#include "omnidwa_test_vehicle.hpp"

using namespace omnidwa;
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {

TEST(DistanceField, SinglePointHandComputed) {
  // One point at a cell centre: cells 0.1 m, box centre 0, half extent 1 -> 20^3 cells with
  // lo = -1; the point (0.05, 0.05, 0.05) is the centre of cell (10, 10, 10), e_P ~ 0.
  DistanceField f({Vec3(0.05, 0.05, 0.05)}, Vec3::Zero(), {.cell_m = 0.1, .half_extent_m = 1.0});
  EXPECT_EQ(f.nx(), 20);
  EXPECT_LT(f.point_offset_m(), 1e-5);
  double lo, hi;
  // Query at the centre of cell (13, 14, 10): D = 0.1 * sqrt(9 + 16) = 0.5, |p - x_c| = 0.
  ASSERT_TRUE(f.bounds(Vec3(0.35, 0.45, 0.05), &lo, &hi));
  EXPECT_NEAR(lo, 0.5, 2e-5);
  EXPECT_NEAR(hi, 0.5, 2e-5);
  EXPECT_FALSE(f.bounds(Vec3(1.5, 0, 0), &lo, &hi));  // outside the box
  EXPECT_THROW(DistanceField({Vec3(3, 0, 0)}, Vec3::Zero(), {.cell_m = 0.1, .half_extent_m = 1.0}), std::invalid_argument);
}

TEST(DistanceField, BoundsContainTheTrueDistance) {
  std::mt19937_64 rng(8);
  std::vector<Vec3> pts;
  for (int i = 0; i < 400; ++i) pts.push_back(test::random_vec(rng, -2.9, 2.9));
  DistanceField f(pts, Vec3::Zero(), {.cell_m = 0.07, .half_extent_m = 3.0});
  BruteForceMap brute(pts);
  for (int i = 0; i < 20000; ++i) {
    const Vec3 p = test::random_vec(rng, -3, 3);
    double lo, hi;
    ASSERT_TRUE(f.bounds(p, &lo, &hi));
    const double d = std::sqrt(brute.nearest_squared(p));
    ASSERT_LE(lo, d);
    ASSERT_GE(hi, d);
    // The band is at most 2 (e_P + half cell diagonal) wide: 2 * 2 * 0.0606 = 0.243 m.
    ASSERT_LE(hi - lo, 4 * 0.07 * std::sqrt(3.0) / 2 + 1e-5);
  }
}

// A box smaller than the point set (clip_to_box): points outside are left out of the transform,
// and the bounds still contain the true distance to ALL points; the field-backed map decides
// exactly as the brute-force oracle.
TEST(DistanceField, ClippedBoxBoundsStillContainTheTrueDistance) {
  std::mt19937_64 rng(81);
  std::vector<Vec3> pts;
  for (int i = 0; i < 600; ++i) pts.push_back(test::random_vec(rng, -3.5, 3.5));
  EXPECT_THROW(DistanceField(pts, Vec3::Zero(), {.cell_m = 0.07, .half_extent_m = 2.0}), std::invalid_argument);
  DistanceField f(pts, Vec3::Zero(), {.cell_m = 0.07, .half_extent_m = 2.0, .clip_to_box = true});
  FieldBackedMap m(pts, Vec3::Zero(), {.cell_m = 0.07, .half_extent_m = 2.0, .clip_to_box = true});
  BruteForceMap brute(pts);
  int decided = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 p = test::random_vec(rng, -2.1, 2.1);
    const double d = std::sqrt(brute.nearest_squared(p));
    double lo, hi;
    if (f.bounds(p, &lo, &hi)) {
      ASSERT_LE(lo, d);
      ASSERT_GE(hi, d);
    }
    const double r = 0.05 + 0.3 * (i % 7) / 6.0;
    ASSERT_EQ(m.any_closer_than(p, r), brute.any_closer_than(p, r)) << i;
    decided += m.classify(p, r) != 2;
  }
  // Points near the box's edge see the outside points (lower bound = edge distance); the
  // field still decides most queries.
  EXPECT_GT(decided, 10000);
}

// >= 100,000 random rollouts: the field-backed backend gives the same first-collision index as
// the KD-tree (and the brute-force oracle), including spheres exactly at the threshold.
TEST(DistanceField, IdenticalDecisionsToKdTreeOn100kRollouts) {
  const VehicleModel v = test::omnicopter();
  const CollisionChecker plain(v), early(v, {.bounding_sphere_early_out = true});
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(0, 1);
  int collisions = 0, undecided = 0, queries = 0;
  for (int w = 0; w < 25; ++w) {
    std::vector<Vec3> pts;
    const int n = 10 + static_cast<int>(u(rng) * 400);
    for (int i = 0; i < n; ++i) pts.push_back(test::random_vec(rng, -2.9, 2.9));
    const KdTreeMap tree(pts);
    const FieldBackedMap field(pts, Vec3::Zero(), {.cell_m = 0.05, .half_extent_m = 3.0});
    TwistBatch tw;
    tw.resize(4000);
    for (int i = 0; i < 4000; ++i) tw.set(i, Twist{test::random_vec(rng, -1, 1), test::random_vec(rng, -1, 1)});
    RolloutBatch rb;
    rb.resize(4000, 10);
    compute_rollouts(Pose{test::random_vec(rng, -1, 1), test::random_quat(rng)}, tw, 1.0, rb, 0, 4000);
    for (int i = 0; i < 4000; ++i) {
      const int a = plain.first_collision(rb, i, tree);
      ASSERT_EQ(plain.first_collision(rb, i, field), a);
      ASSERT_EQ(early.first_collision(rb, i, field), a);
      collisions += a >= 0;
      const Vec3 p = rb.position(i, 9);
      ++queries;
      undecided += field.classify(p, 0.3) == 2;
    }
    // Threshold: an obstacle exactly r = 0.25 away (dyadic, exact) from the query point,
    // among a few others; a point exactly at r is not a collision, one 1/1024 nearer is.
    for (int c = 0; c < 20; ++c) {
      const Vec3 p(std::round(u(rng) * 64) / 64, std::round(u(rng) * 64) / 64, 0.5);
      for (double d : {0.25, 0.25 - 1.0 / 1024}) {
        std::vector<Vec3> with{p + Vec3(d, 0, 0), p + Vec3(0, 0.7, 0), p + Vec3(-0.4, -0.4, 0.1)};
        const KdTreeMap t2(with);
        const FieldBackedMap f2(with, p, {.cell_m = 0.05, .half_extent_m = 1.0});
        ASSERT_EQ(f2.any_closer_than(p, 0.25), t2.any_closer_than(p, 0.25));
        ASSERT_EQ(f2.any_closer_than(p, 0.25), d < 0.25);
      }
    }
  }
  EXPECT_GT(collisions, 10000);
  EXPECT_LT(collisions, 90000);
  // The field decides most queries itself (otherwise it would be pointless).
  EXPECT_LT(undecided, queries / 2);
}
}  // namespace OMNIDWA_UNITY_ID
