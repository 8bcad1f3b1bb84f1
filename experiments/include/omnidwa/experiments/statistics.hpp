#pragma once
// Statistics of Monte-Carlo trials and experiments (paper section III): binomial confidence
// intervals, order statistics, the least-squares line of Fig. 1, and the trial-grading
// function of the weight tuning (section III-C). Pure functions; no allocation beyond a
// sorted copy where stated; thread-safe.
#include <span>
#include <string>
#include <vector>

#include "omnidwa/sim/metrics.hpp"

namespace omnidwa::experiments {

//! z of a two-sided 95 % normal interval.
inline constexpr double kZ95 = 1.959964;

struct Interval {
  double low = 0.0;
  double high = 1.0;
};

//! Wilson score interval of a binomial proportion `successes / n`:
//!   centre = (p + z^2/(2n)) / (1 + z^2/n),
//!   half   = z sqrt(p (1 - p)/n + z^2/(4 n^2)) / (1 + z^2/n),
//! clamped to [0, 1]. n = 0 gives [0, 1] (no information). Throws std::invalid_argument
//! unless 0 <= successes <= n.
Interval wilson_interval(int successes, int n, double z = kZ95);

//! Arithmetic mean; NaN for an empty span.
double mean(std::span<const double> x);

//! The q-th percentile (q in [0, 100]) with LINEAR INTERPOLATION BETWEEN ORDER STATISTICS,
//! numpy's default (`numpy.percentile(x, q)`, method "linear"): with the values sorted
//! x_(0) <= ... <= x_(n-1), h = (n - 1) q / 100, the result is
//! x_(floor h) + (h - floor h) (x_(floor h + 1) - x_(floor h)). NaN for an empty span;
//! std::invalid_argument for q outside [0, 100]. Sorts a copy (allocates).
double percentile(std::span<const double> x, double q);

//! percentile(x, 50).
double median(std::span<const double> x);

struct MetricStats {
  double mean = 0.0, median = 0.0, p95 = 0.0, max = 0.0;
};
//! mean, median, 95th percentile (definition above) and largest value of x; all NaN when x is empty.
MetricStats summarize(std::span<const double> x);

//! Least-squares line y = a x + b (Fig. 1: t_loop = a N_o + b).
struct LineFit {
  double a = 0.0;  //!< slope
  double b = 0.0;  //!< intercept
  double r2 = 0.0; //!< coefficient of determination (1 when every point is on the line)
  int n = 0;       //!< points used
  //! x at which the line reaches y: (y - b) / a (may be negative: the line is above y
  //! already at x = 0). A flat line (a == 0) gives +inf, or 0 when b == y.
  double crossing(double y) const;
};
//! Ordinary least squares over (x[i], y[i]). Throws std::invalid_argument when the spans
//! differ in length, hold fewer than 2 points, or every x is the same.
LineFit fit_line(std::span<const double> x, std::span<const double> y);

//! The paper's trial-grading function (section III-C): "a weighted trial-grading function
//! ... based on the average cross-track error, average orientation heading error, total
//! covered distance, and average 'lookahead' error". LOWER IS BETTER:
//!
//!   grade = w_ct   * cross_track_mean_m       / cross_track_ref_m
//!         + w_head * heading_error_mean_deg   / heading_ref_deg
//!         + w_dist * (1 - progress_ratio)
//!         + w_look * lookahead_error_mean_deg / lookahead_ref_deg
//!         + collision_penalty * [outcome == collision]
//!
//! Covered distance is a REWARD, entered as the penalty (1 - progress_ratio): progress_ratio
//! is the planner's monotonic progress along the path divided by the path length, in [0, 1],
//! and 1 for a successful trial. We use path progress and not the flown distance because the
//! flown distance also grows with detours and oscillation, which the grade should not reward;
//! a trial that did not finish covers less of the path and is graded worse by exactly the
//! fraction it missed. The reference scales make the terms dimensionless (defaults: the
//! paper's E4 figures, 0.1 m, 13 deg and 10 deg). The collision penalty is our addition (the
//! paper's tuning path had no obstacles, where it never applies).
struct GradingWeights {
  std::string name = "baseline";
  double cross_track = 0.25;
  double heading = 0.25;
  double distance = 0.25;
  double lookahead = 0.25;
  double cross_track_ref_m = 0.1;
  double heading_ref_deg = 13.0;
  double lookahead_ref_deg = 10.0;
  double collision_penalty = 1.0;

  //! Baseline: the four terms weighted equally (0.25 each).
  static GradingWeights baseline() { return {}; }
  //! Facing-Focused: the look-ahead term dominates (0.55; the other three 0.15 each).
  static GradingWeights facing_focused() { return {"facing", 0.15, 0.15, 0.15, 0.55}; }
  //! "baseline" or "facing" (also "facing-focused"); std::invalid_argument naming the value
  //! and the valid names otherwise.
  static GradingWeights by_name(const std::string& name);
  //! Every problem (negative or non-finite weight, non-positive scale), naming the field.
  std::vector<std::string> validate() const;
};

//! What the grade of one trial reads.
struct GradedTrial {
  sim::Outcome outcome = sim::Outcome::Timeout;
  double cross_track_mean_m = 0.0;
  double heading_error_mean_deg = 0.0;
  double lookahead_error_mean_deg = 0.0;
  double progress_ratio = 0.0;  //!< in [0, 1]; clamped
};

//! The grade of one trial (formula above; lower is better).
double grade_trial(const GradedTrial& t, const GradingWeights& w);

}  // namespace omnidwa::experiments
