#include <gtest/gtest.h>

#include "omnidwa/dynamic_window.hpp"

using namespace omnidwa;
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {

TEST(DynamicWindow, InsideLimits) {
  Limits l;  // v_max 1 (all axes); a_max 1 linear, 1.5 angular
  const Twist cur{Vec3(0.5, -0.95, 0.0), Vec3(0.0, 0.9, -1.0)};
  const auto w = compute_dynamic_window(cur, l, 0.2);
  // vx: [0.5-0.2, 0.5+0.2] = [0.3, 0.7]; vy: [max(-1, -1.15), -0.75] = [-1, -0.75]
  EXPECT_DOUBLE_EQ(w.lo[0], 0.3);
  EXPECT_DOUBLE_EQ(w.hi[0], 0.7);
  EXPECT_DOUBLE_EQ(w.lo[1], -1.0);
  EXPECT_DOUBLE_EQ(w.hi[1], -0.95 + 0.2);
  // wy: [0.9-0.3, min(1, 1.2)] = [0.6, 1.0]; wz: [max(-1, -1.3), -0.7] = [-1, -0.7]
  EXPECT_DOUBLE_EQ(w.lo[4], 0.6);
  EXPECT_DOUBLE_EQ(w.hi[4], 1.0);
  EXPECT_DOUBLE_EQ(w.lo[5], -1.0);
  EXPECT_DOUBLE_EQ(w.hi[5], -0.7);
  EXPECT_TRUE(w.contains(cur));
}

TEST(DynamicWindow, SlightlyOutsideLimitsDeceleratesWithinLimits) {
  Limits l;
  const auto w = compute_dynamic_window(Twist{Vec3(1.1, 0, 0), Vec3::Zero()}, l, 0.2);
  // vx = 1.1 > 1: [max(-1, 0.9), min(1, 1.3)] = [0.9, 1.0]: every command slows down.
  EXPECT_DOUBLE_EQ(w.lo[0], 1.1 - 0.2);
  EXPECT_DOUBLE_EQ(w.hi[0], 1.0);
}

TEST(DynamicWindow, FarOutsideLimitsCollapsesToTheLimit) {
  Limits l;
  const auto w = compute_dynamic_window(Twist{Vec3(3.0, -2.0, 0), Vec3::Zero()}, l, 0.2);
  // vx = 3: reachable [2.8, 3.2] misses [-1, 1]: window = {1}; vy = -2: window = {-1}.
  EXPECT_DOUBLE_EQ(w.lo[0], 1.0);
  EXPECT_DOUBLE_EQ(w.hi[0], 1.0);
  EXPECT_DOUBLE_EQ(w.lo[1], -1.0);
  EXPECT_DOUBLE_EQ(w.hi[1], -1.0);
}

TEST(DynamicWindow, BrakingCommandIsClosestToZero) {
  Limits l;
  const auto w = compute_dynamic_window(Twist{Vec3(0.5, -0.1, 0), Vec3(0, 0, -0.9)}, l, 0.2);
  const Twist b = w.closest_to_zero();
  // vx window [0.3, 0.7] -> 0.3; vy [-0.3, 0.1] -> 0; wz [-1, -0.6] -> -0.6
  EXPECT_DOUBLE_EQ(b.v_B.x(), 0.3);
  EXPECT_DOUBLE_EQ(b.v_B.y(), 0.0);
  EXPECT_NEAR(b.omega_B.z(), -0.6, 1e-15);
}
}  // namespace OMNIDWA_UNITY_ID
