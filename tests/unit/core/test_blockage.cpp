#include <gtest/gtest.h>

#include "omnidwa/blockage.hpp"

namespace omnidwa {
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

PlanCounts counts(std::size_t feasible, std::size_t stat, std::size_t unk, std::size_t tilt, std::size_t unobs) {
  PlanCounts c;
  c.feasible = feasible;
  c.rejected_static = stat;
  c.rejected_unknown = unk;
  c.rejected_tilt = tilt;
  c.rejected_unobserved = unobs;
  c.sampled = feasible + stat + unk + tilt + unobs;
  return c;
}

TEST(Blockage, SumsTheWindowAndNamesTheConstraintThatRejectedMost) {
  BlockageWindow w;
  w.add(counts(10, 50, 60, 0, 5), 1.0);
  w.add(counts(2, 80, 10, 3, 0), 1.05);
  const Blockage b = w.report(Vec3(1, 2, 3));
  EXPECT_EQ(b.cycles, 2u);
  EXPECT_EQ(b.feasible, 12u);
  EXPECT_EQ(b.rejected_static, 130u);
  EXPECT_EQ(b.rejected_unknown, 70u);
  EXPECT_EQ(b.rejected_tilt, 3u);
  EXPECT_EQ(b.rejected_unobserved, 5u);
  EXPECT_EQ(b.sampled, 220u);
  EXPECT_EQ(b.blocked_by, BlockedBy::StaticMap);
  EXPECT_DOUBLE_EQ(b.arc_length_m, 1.05);  // the last cycle's progress
  EXPECT_EQ(b.p_W, Vec3(1, 2, 3));
  EXPECT_EQ(b.text(), "the static map (130 of 208 rejected samples; 6 feasible per cycle over 2 cycles); at (1.00, 2.00, 3.00), s = 1.05 m");
  // Unknown obstacles dominate a later window; reset forgets the first.
  w.reset();
  w.add(counts(0, 1, 90, 0, 0), 2.0);
  EXPECT_EQ(w.report(Vec3::Zero()).blocked_by, BlockedBy::UnknownObstacles);
  EXPECT_EQ(w.report(Vec3::Zero()).cycles, 1u);
  w.reset();
  w.add(counts(0, 0, 0, 4, 9), 2.0);
  EXPECT_EQ(w.report(Vec3::Zero()).blocked_by, BlockedBy::UnobservedSpace);
  w.reset();
  w.add(counts(0, 0, 0, 9, 4), 2.0);
  EXPECT_EQ(w.report(Vec3::Zero()).blocked_by, BlockedBy::TiltEnvelope);
}

TEST(Blockage, NothingRejectedIsALocalMinimum) {
  BlockageWindow w;
  w.add(counts(100, 0, 0, 0, 0), 0.5);
  const Blockage b = w.report(Vec3::Zero());
  EXPECT_EQ(b.blocked_by, BlockedBy::None);
  EXPECT_NE(b.text().find("local minimum"), std::string::npos) << b.text();
  EXPECT_STREQ(to_string(BlockedBy::None), "none");
  EXPECT_STREQ(to_string(BlockedBy::UnknownObstacles), "unknown_obstacles");
}

}  // namespace
}  // namespace OMNIDWA_UNITY_ID
}  // namespace omnidwa
