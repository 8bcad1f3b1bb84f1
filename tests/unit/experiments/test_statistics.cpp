// Statistics of trials and experiments (omnidwa/experiments/statistics.hpp), against
// hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "omnidwa/experiments/statistics.hpp"

using namespace omnidwa::sim;
using namespace omnidwa::experiments;
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {

TEST(Statistics, WilsonIntervalMatchesHandComputedValues) {
  // 8/10, z = 1.959964: centre (0.8 + z^2/20)/(1 + z^2/10) = 0.71674,
  // half z sqrt(0.016 + z^2/400)/(1 + z^2/10) = 0.22658.
  const Interval a = wilson_interval(8, 10);
  EXPECT_NEAR(a.low, 0.4902, 5e-5);
  EXPECT_NEAR(a.high, 0.9433, 5e-5);
  // 0/10: [0, z^2/(n + z^2)] = [0, 0.27753]; 10/10: [n/(n + z^2), 1] = [0.72247, 1].
  const Interval z = wilson_interval(0, 10);
  EXPECT_EQ(z.low, 0.0);
  EXPECT_NEAR(z.high, 0.27753, 5e-5);
  const Interval f = wilson_interval(10, 10);
  EXPECT_NEAR(f.low, 0.72247, 5e-5);
  EXPECT_EQ(f.high, 1.0);
  // 1/2 of 100: symmetric around 0.5.
  const Interval h = wilson_interval(50, 100);
  EXPECT_NEAR(h.low + h.high, 1.0, 1e-12);
  EXPECT_NEAR(h.low, 0.40383, 5e-5);
  // No trials: no information.
  const Interval e = wilson_interval(0, 0);
  EXPECT_EQ(e.low, 0.0);
  EXPECT_EQ(e.high, 1.0);
  EXPECT_THROW(wilson_interval(11, 10), std::invalid_argument);
  EXPECT_THROW(wilson_interval(-1, 10), std::invalid_argument);
}

TEST(Statistics, PercentileIsNumpysLinearInterpolation) {
  // numpy.percentile([1, 2, 3, 4], 95) = 3.85; ([10, 20, 30, 40, 50], 95) = 48.
  const std::vector<double> a{4, 1, 3, 2};  // unsorted on purpose
  EXPECT_NEAR(percentile(a, 95), 3.85, 1e-12);
  EXPECT_NEAR(percentile(std::vector<double>{10, 20, 30, 40, 50}, 95), 48.0, 1e-12);
  EXPECT_NEAR(percentile(std::vector<double>{10, 20, 30, 40, 50}, 10), 14.0, 1e-12);
  EXPECT_EQ(percentile(a, 0), 1.0);
  EXPECT_EQ(percentile(a, 100), 4.0);
  EXPECT_EQ(median(a), 2.5);
  EXPECT_EQ(median(std::vector<double>{3, 1, 2}), 2.0);
  EXPECT_EQ(percentile(std::vector<double>{7}, 95), 7.0);
  EXPECT_TRUE(std::isnan(percentile(std::vector<double>{}, 50)));
  EXPECT_TRUE(std::isnan(mean(std::vector<double>{})));
  EXPECT_THROW(percentile(a, 101), std::invalid_argument);
  EXPECT_THROW(percentile(a, -1), std::invalid_argument);
  const MetricStats s = summarize(std::vector<double>{1, 2, 3, 4, 10});
  EXPECT_DOUBLE_EQ(s.mean, 4.0);
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  EXPECT_NEAR(s.p95, 8.8, 1e-12);  // h = 3.8: 4 + 0.8 * 6
}

TEST(Statistics, LineFitIsExactOnALineAndGivesTheCrossing) {
  // t = 0.002 N + 0.092 reaches 0.2 s at N = 54 (the paper's Fig. 1 figure).
  std::vector<double> x, y;
  for (double n : {0.0, 10.0, 25.0, 40.0, 80.0}) {
    x.push_back(n);
    y.push_back(0.002 * n + 0.092);
  }
  const LineFit f = fit_line(x, y);
  EXPECT_NEAR(f.a, 0.002, 1e-15);
  EXPECT_NEAR(f.b, 0.092, 1e-14);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  EXPECT_EQ(f.n, 5);
  EXPECT_NEAR(f.crossing(0.2), 54.0, 1e-9);
  // Hand-computed least squares: (0,1) (1,3) (2,2) (3,5): sxy = 5.5, sxx = 5 -> a = 1.1, b = 1.1.
  const LineFit g = fit_line(std::vector<double>{0, 1, 2, 3}, std::vector<double>{1, 3, 2, 5});
  EXPECT_NEAR(g.a, 1.1, 1e-12);
  EXPECT_NEAR(g.b, 1.1, 1e-12);
  EXPECT_NEAR(g.crossing(3.3), 2.0, 1e-12);
  EXPECT_LT(g.r2, 1.0);
  // Flat line: never crosses a higher level.
  const LineFit flat = fit_line(std::vector<double>{0, 1}, std::vector<double>{0.1, 0.1});
  EXPECT_TRUE(std::isinf(flat.crossing(0.2)));
  EXPECT_THROW(fit_line(std::vector<double>{1, 2}, std::vector<double>{1}), std::invalid_argument);
  EXPECT_THROW(fit_line(std::vector<double>{1}, std::vector<double>{1}), std::invalid_argument);
  EXPECT_THROW(fit_line(std::vector<double>{2, 2}, std::vector<double>{1, 3}), std::invalid_argument);
}

TEST(Statistics, GradingFunctionHandComputed) {
  GradedTrial t;
  t.outcome = Outcome::Timeout;
  t.cross_track_mean_m = 0.05;       // 0.5 x the 0.1 m reference
  t.heading_error_mean_deg = 13.0;   // 1 x the 13 deg reference
  t.lookahead_error_mean_deg = 5.0;  // 0.5 x the 10 deg reference
  t.progress_ratio = 0.8;            // missed 0.2 of the path
  // Baseline: 0.25 (0.5 + 1 + 0.2 + 0.5) = 0.55.
  EXPECT_NEAR(grade_trial(t, GradingWeights::baseline()), 0.55, 1e-12);
  // Facing-Focused: 0.15 (0.5 + 1 + 0.2) + 0.55 * 0.5 = 0.53.
  EXPECT_NEAR(grade_trial(t, GradingWeights::facing_focused()), 0.53, 1e-12);
  // A collision adds the penalty; progress is clamped to [0, 1].
  t.outcome = Outcome::Collision;
  EXPECT_NEAR(grade_trial(t, GradingWeights::baseline()), 1.55, 1e-12);
  t.outcome = Outcome::Success;
  t.progress_ratio = 1.7;
  EXPECT_NEAR(grade_trial(t, GradingWeights::baseline()), 0.5, 1e-12);
  // Custom weights and scales.
  GradingWeights w;
  w.cross_track = 1, w.heading = 0, w.distance = 0, w.lookahead = 0, w.cross_track_ref_m = 0.05;
  EXPECT_NEAR(grade_trial(t, w), 1.0, 1e-12);
  // Lower is better: a worse trial grades higher.
  GradedTrial worse = t;
  worse.heading_error_mean_deg = 30;
  EXPECT_GT(grade_trial(worse, GradingWeights::baseline()), grade_trial(t, GradingWeights::baseline()));
}

TEST(Statistics, GradingPresetsAndValidation) {
  EXPECT_EQ(GradingWeights::by_name("baseline").name, "baseline");
  EXPECT_EQ(GradingWeights::by_name("facing").lookahead, 0.55);
  try {
    GradingWeights::by_name("nope");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'nope'"), std::string::npos);
  }
  EXPECT_TRUE(GradingWeights::baseline().validate().empty());
  GradingWeights w;
  w.heading = -1;
  w.lookahead_ref_deg = 0;
  const auto p = w.validate();
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NE(p[0].find("grading.heading"), std::string::npos);
  EXPECT_NE(p[1].find("grading.lookahead_ref_deg"), std::string::npos);
}
}  // namespace OMNIDWA_UNITY_ID
