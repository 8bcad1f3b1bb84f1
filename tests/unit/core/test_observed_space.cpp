// ObservedSpace: a point is observed free when a recent frame's pixel saw past it by the margin;
// the ring is bounded by count and age.
#include <gtest/gtest.h>

#include <cmath>

#include "omnidwa/observed_space.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

// A 64 x 48 camera at c_W looking along world +x (camera x = world -y, y = world -z).
DepthFrame frame_at(const Vec3& c_W, double depth) {
  DepthFrame f;
  f.camera = {64, 48, 32.0, 32.0, 31.5, 23.5, 0.2, 5.0};
  f.T_W_C = {c_W, Quat(0.5, -0.5, 0.5, -0.5)};
  f.depth_m.assign(f.camera.pixel_count(), depth);
  return f;
}

}  // namespace

TEST(ObservedSpace, FreeOnlyShortOfTheMeasuredDepthByTheMargin) {
  ObservedSpace o;
  ASSERT_TRUE(o.problems().empty());
  EXPECT_FALSE(o.observed_free(Vec3(1, 0, 0), 0.0));  // nothing stored: nothing observed
  ASSERT_TRUE(o.add(frame_at(Vec3::Zero(), 2.0), 0.0));
  EXPECT_EQ(o.size(), 1u);
  EXPECT_TRUE(o.observed_free(Vec3(1, 0, 0), 0.5));     // 1 + 0.5 < 2
  EXPECT_TRUE(o.observed_free(Vec3(1.4, 0.3, -0.2), 0.5));
  EXPECT_FALSE(o.observed_free(Vec3(1.5, 0, 0), 0.5));  // 1.5 + 0.5 is not < 2
  EXPECT_FALSE(o.observed_free(Vec3(2.5, 0, 0), 0.0));  // behind the surface
  EXPECT_FALSE(o.observed_free(Vec3(-1, 0, 0), 0.0));   // behind the camera
  EXPECT_FALSE(o.observed_free(Vec3(0.1, 0, 0), 0.0));  // nearer than the min range
  EXPECT_FALSE(o.observed_free(Vec3(1, 1.5, 0), 0.0));  // out of the field of view (45 deg half-width)
  EXPECT_FALSE(o.observed_free(Vec3(1, 0, 0), -0.1));   // a negative margin is refused
  EXPECT_FALSE(o.observed_free(Vec3(NAN, 0, 0), 0.1));
}

TEST(ObservedSpace, NoReturnIsFreeUpToMaxRangeAndNoInfoNever) {
  ObservedSpace o;
  DepthFrame f = frame_at(Vec3::Zero(), DepthFrame::kNoReturn);
  // Columns >= 32 have no information.
  for (int v = 0; v < 48; ++v)
    for (int u = 32; u < 64; ++u) f.depth_m[static_cast<std::size_t>(v * 64 + u)] = DepthFrame::kNoInfo;
  ASSERT_TRUE(o.add(f, 0.0));
  // Camera x = world -y: world y > 0 is camera x < 0, columns < 31.5 (returns-free).
  EXPECT_TRUE(o.observed_free(Vec3(4.0, 0.5, 0), 0.5));   // 4 + 0.5 <= 5
  EXPECT_FALSE(o.observed_free(Vec3(4.8, 0.5, 0), 0.5));  // 4.8 + 0.5 > 5
  EXPECT_FALSE(o.observed_free(Vec3(1.0, -0.5, 0), 0.0)); // a kNoInfo pixel
}

TEST(ObservedSpace, AnyRecentFrameCountsAndTheRingIsBounded) {
  ObservedSpace o({.max_frames = 2, .max_age_s = 1.0});
  ASSERT_TRUE(o.add(frame_at(Vec3(0, 0, 0), 1.0), 0.0));    // sees free to x < 1 - m
  ASSERT_TRUE(o.add(frame_at(Vec3(0, 5, 0), 1.0), 0.1));    // another place
  EXPECT_TRUE(o.observed_free(Vec3(0.5, 0, 0), 0.2));      // the older frame
  EXPECT_TRUE(o.observed_free(Vec3(0.5, 5, 0), 0.2));      // the newer frame
  ASSERT_TRUE(o.add(frame_at(Vec3(0, 10, 0), 1.0), 0.2));  // count bound: the first is overwritten
  EXPECT_EQ(o.size(), 2u);
  EXPECT_FALSE(o.observed_free(Vec3(0.5, 0, 0), 0.2));
  EXPECT_TRUE(o.observed_free(Vec3(0.5, 5, 0), 0.2));
  EXPECT_EQ(o.expire(1.15), 1u);  // age bound: 1.15 - 0.1 > 1
  EXPECT_FALSE(o.observed_free(Vec3(0.5, 5, 0), 0.2));
  EXPECT_TRUE(o.observed_free(Vec3(0.5, 10, 0), 0.2));
  ASSERT_TRUE(o.add(frame_at(Vec3(0, 0, 0), 1.0), 5.0));  // add expires at its stamp too
  EXPECT_EQ(o.size(), 1u);
  EXPECT_FALSE(o.observed_free(Vec3(0.5, 10, 0), 0.2));
  EXPECT_EQ(o.expire(NAN), 0u);
  o.clear();
  EXPECT_TRUE(o.empty());
}

TEST(ObservedSpace, InvalidParamsAndFramesAreRefused) {
  ObservedSpace bad({.max_frames = 0, .max_age_s = -1.0});
  ASSERT_EQ(bad.problems().size(), 2u);
  EXPECT_NE(bad.problems()[0].find("max_frames"), std::string::npos);
  EXPECT_NE(bad.problems()[1].find("max_age_s"), std::string::npos);
  EXPECT_FALSE(bad.add(frame_at(Vec3::Zero(), 1.0), 0.0));
  ObservedSpace o;
  DepthFrame f = frame_at(Vec3::Zero(), 1.0);
  f.depth_m.pop_back();
  EXPECT_FALSE(o.add(f, 0.0));
  EXPECT_FALSE(o.add(frame_at(Vec3::Zero(), 1.0), NAN));
  EXPECT_TRUE(o.empty());
}
}  // namespace OMNIDWA_UNITY_ID
