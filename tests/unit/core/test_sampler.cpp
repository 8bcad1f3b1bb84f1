#include <gtest/gtest.h>

#include <map>

#include "omnidwa/sampler.hpp"

using namespace omnidwa;

namespace {
DynamicWindow test_window() {
  Limits l;
  return compute_dynamic_window(Twist{Vec3(0.5, 0, -0.2), Vec3(0.1, 0, 0.3)}, l, 0.2);
}
}  // namespace

TEST(Sampler, StageCountsFollowTheRoundingRule) {
  SamplerConfig c;
  c.samples = 1001;  // f = round(250.25) = 250, b = round(250.25) = 250, e = 1001 - 500 = 501
  auto s = stage_counts(c);
  EXPECT_EQ(s.focused, 250);
  EXPECT_EQ(s.boundary, 250);
  EXPECT_EQ(s.exploration, 501);
  c.samples = 10;
  c.exploration_ratio = 0.1, c.focused_ratio = 0.85, c.boundary_ratio = 0.05;  // 8.5 -> 9, 0.5 -> 1, e = 0
  s = stage_counts(c);
  EXPECT_EQ(s.focused, 9);
  EXPECT_EQ(s.boundary, 1);
  EXPECT_EQ(s.exploration, 0);
}

TEST(Sampler, ValidatesRatios) {
  SamplerConfig c;
  c.exploration_ratio = 0.6;  // sum 1.1
  ASSERT_FALSE(c.validate().empty());
  EXPECT_NE(c.validate()[0].find("must be 1"), std::string::npos);
  c = SamplerConfig{};
  c.focused_sigma = -1;
  EXPECT_FALSE(c.validate().empty());
  EXPECT_TRUE(SamplerConfig{}.validate().empty());
}

TEST(Sampler, AdaptiveStagesCountsWindowAndInterleaving) {
  SamplerConfig c;
  c.samples = 1000;
  const auto w = test_window();
  const Twist best{Vec3(0.6, 0.1, -0.1), Vec3(0, 0, 0.4)};
  Rng rng(1);
  TwistBatch tw;
  std::vector<SampleStage> st;
  sample_twists(c, w, Twist{Vec3(0.5, 0, -0.2), Vec3(0.1, 0, 0.3)}, best, rng, tw, st);
  ASSERT_EQ(tw.size(), 1002u);
  EXPECT_EQ(st[0], SampleStage::Current);
  EXPECT_EQ(st[1], SampleStage::PreviousBest);
  std::map<SampleStage, int> n;
  for (std::size_t i = 0; i < tw.size(); ++i) {
    ++n[st[i]];
    EXPECT_TRUE(w.contains(tw.get(i))) << i;
  }
  EXPECT_EQ(n[SampleStage::Exploration], 500);
  EXPECT_EQ(n[SampleStage::Focused], 250);
  EXPECT_EQ(n[SampleStage::Boundary], 250);
  // Interleaved: the first 100 samples hold the stages in proportion (50/25/25 +-1).
  std::map<SampleStage, int> head;
  for (std::size_t i = 2; i < 102; ++i) ++head[st[i]];
  EXPECT_NEAR(head[SampleStage::Exploration], 50, 1);
  EXPECT_NEAR(head[SampleStage::Focused], 25, 1);
  // Boundary samples have at least one axis exactly on a window limit.
  for (std::size_t i = 2; i < tw.size(); ++i) {
    if (st[i] != SampleStage::Boundary) continue;
    const auto a = tw.get(i).to_array();
    bool pinned = false;
    for (int d = 0; d < 6; ++d) pinned |= (a[d] == w.lo[d] || a[d] == w.hi[d]);
    EXPECT_TRUE(pinned);
  }
  // Focused samples cluster around the previous best: mean within 0.02 of it on vx
  // (sigma = 0.1 * width 0.4 = 0.04 m/s; 250 samples -> standard error 0.0025).
  double mean = 0;
  for (std::size_t i = 2; i < tw.size(); ++i)
    if (st[i] == SampleStage::Focused) mean += tw.v[0][i] / 250.0;
  EXPECT_NEAR(mean, 0.6, 0.02);
}

TEST(Sampler, DeterministicForASeed) {
  SamplerConfig c;
  c.samples = 300;
  const auto w = test_window();
  TwistBatch a, b;
  std::vector<SampleStage> sa, sb;
  Rng r1(99), r2(99);
  sample_twists(c, w, Twist{}, Twist{}, r1, a, sa);
  sample_twists(c, w, Twist{}, Twist{}, r2, b, sb);
  for (int d = 0; d < 6; ++d) EXPECT_EQ(a.v[d], b.v[d]);
  Rng r3(100);
  sample_twists(c, w, Twist{}, Twist{}, r3, b, sb);
  EXPECT_NE(a.v[0], b.v[0]);
}

TEST(Sampler, UniformIsAllUniform) {
  SamplerConfig c;
  c.kind = SamplerKind::Uniform;
  c.samples = 200;
  Rng rng(3);
  TwistBatch tw;
  std::vector<SampleStage> st;
  const auto w = test_window();
  sample_twists(c, w, Twist{}, Twist{}, rng, tw, st);
  for (std::size_t i = 2; i < tw.size(); ++i) {
    EXPECT_EQ(st[i], SampleStage::Uniform);
    EXPECT_TRUE(w.contains(tw.get(i)));
  }
}
