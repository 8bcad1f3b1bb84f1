#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "omnidwa/sampler.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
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

namespace {
// Kolmogorov-Smirnov statistic sup_x |F_n(x) - F(x)| of the sorted sample xs against cdf.
template <class Cdf>
double ks_statistic(const std::vector<double>& xs, Cdf cdf) {
  const double n = static_cast<double>(xs.size());
  double d = 0.0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const double f = cdf(xs[i]);
    d = std::max({d, static_cast<double>(i + 1) / n - f, f - static_cast<double>(i) / n});
  }
  return d;
}
double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
}  // namespace

// The per-sample stream's Gaussian (the ziggurat in sampler.cpp) is N(0, 1), drawn through
// sample_twists_streams: every sample Focused (f_r = 1), best = 0 in the window [-64, 64] on
// every axis and sigma = 1/128, so sigma * width = 1 exactly and each axis value is the stream's
// normal itself, bit for bit (clamping would need |x| > 64). 170,000 samples x 6 axes =
// 1,020,000 normals, standardised per axis as (a - best) / (sigma * width).
TEST(Sampler, StreamGaussianIsStandardNormal) {
  SamplerConfig c;
  c.samples = 170000;
  c.exploration_ratio = 0.0, c.focused_ratio = 1.0, c.boundary_ratio = 0.0;
  c.focused_sigma = 1.0 / 128.0;
  ASSERT_TRUE(c.validate().empty());
  DynamicWindow w;
  w.lo.fill(-64.0);
  w.hi.fill(64.0);
  std::vector<SampleStage> stages;
  assign_stages(c, stages);
  TwistBatch tw;
  tw.resize(stages.size());
  sample_twists_streams(c, w, Twist{}, Twist{}, 20240611, stages, tw, 0, stages.size());
  std::vector<double> xs;
  xs.reserve(6 * static_cast<std::size_t>(c.samples));
  for (std::size_t i = 2; i < stages.size(); ++i) {
    ASSERT_EQ(stages[i], SampleStage::Focused);
    for (int d = 0; d < 6; ++d) xs.push_back((tw.v[d][i] - 0.0) / (c.focused_sigma * w.width(d)));
  }
  const double n = static_cast<double>(xs.size());
  ASSERT_EQ(xs.size(), 1020000u);
  double sum = 0.0;
  for (double x : xs) sum += x;
  const double mean = sum / n;
  double ss = 0.0, beyond3 = 0.0, beyond4 = 0.0;
  for (double x : xs) {
    ss += (x - mean) * (x - mean);
    beyond3 += std::abs(x) > 3.0;
    beyond4 += std::abs(x) > 4.0;
  }
  const double var = ss / (n - 1.0);
  // Standard error of the mean 1 / sqrt(n) = 0.00099: the bound 0.005 is ~5 of them.
  EXPECT_NEAR(mean, 0.0, 0.005);
  // Standard error of the variance sqrt(2 / n) = 0.0014: the bound 0.005 is ~3.5 of them.
  EXPECT_NEAR(var, 1.0, 0.005);
  // P(|x| > 3) = erfc(3 / sqrt(2)) = 0.0026998: ~2754 expected, sd ~52 (10 % = ~5 sd).
  EXPECT_NEAR(beyond3 / n, 0.0026998, 0.1 * 0.0026998);
  // P(|x| > 4) = erfc(4 / sqrt(2)) = 6.33e-5: ~65 expected, so the tail is reached.
  EXPECT_GT(beyond4, 0.0);
  // Kolmogorov-Smirnov against Phi: the 1 % critical value is 1.63 / sqrt(n) = 0.00161.
  std::sort(xs.begin(), xs.end());
  EXPECT_LT(ks_statistic(xs, normal_cdf), 1.63 / std::sqrt(n));
  // The ziggurat's wedges near the base and its tail (beyond r = 3.654): the |x| > 3 values
  // (~2754) follow Phi conditioned on |x| > 3, i.e. the CDF of |x| is
  // 1 - erfc(t / sqrt(2)) / erfc(3 / sqrt(2)), again at the 1 % level 1.63 / sqrt(m).
  std::vector<double> tail;
  for (double x : xs)
    if (std::abs(x) > 3.0) tail.push_back(std::abs(x));
  std::sort(tail.begin(), tail.end());
  const double tail3 = std::erfc(3.0 / std::sqrt(2.0));
  EXPECT_LT(ks_statistic(tail, [&](double t) { return 1.0 - std::erfc(t / std::sqrt(2.0)) / tail3; }),
            1.63 / std::sqrt(static_cast<double>(tail.size())));
}

// Every stream sample depends only on (seed, index): filled one index at a time in reverse
// order it is the same bit for bit as in one pass; another seed gives other samples; and the
// default Adaptive mix (all three stages) stays in the window with Focused samples around the
// previous best.
TEST(Sampler, StreamSamplesDependOnlyOnSeedAndIndex) {
  SamplerConfig c;
  c.samples = 3000;
  const auto w = test_window();
  const Twist best{Vec3(0.6, 0.1, -0.1), Vec3(0, 0, 0.4)};
  std::vector<SampleStage> stages;
  assign_stages(c, stages);
  TwistBatch whole, single, other;
  for (auto* b : {&whole, &single, &other}) b->resize(stages.size());
  sample_twists_streams(c, w, Twist{}, best, 7, stages, whole, 0, stages.size());
  for (std::size_t i = stages.size(); i-- > 0;) sample_twists_streams(c, w, Twist{}, best, 7, stages, single, i, i + 1);
  sample_twists_streams(c, w, Twist{}, best, 8, stages, other, 0, stages.size());
  for (int d = 0; d < 6; ++d) EXPECT_EQ(whole.v[d], single.v[d]) << d;
  int differ = 0;
  for (std::size_t i = 2; i < stages.size(); ++i) differ += whole.v[0][i] != other.v[0][i];
  // Only Boundary samples pinned on vx to the same limit coincide: 750 x 32/63 x 1/2 = ~190,
  // so ~2810 of the 3000 differ.
  EXPECT_GT(differ, 2700);
  double mean = 0.0;
  int focused = 0;
  for (std::size_t i = 0; i < stages.size(); ++i) {
    EXPECT_TRUE(w.contains(whole.get(i))) << i;
    if (stages[i] == SampleStage::Focused) mean += whole.v[0][i], ++focused;
  }
  ASSERT_EQ(focused, 750);
  // vx: sigma 0.1 x width 0.4 = 0.04 m/s around 0.6, 750 samples: standard error 0.0015.
  EXPECT_NEAR(mean / focused, 0.6, 0.01);
}
}  // namespace OMNIDWA_UNITY_ID
