#include "omnidwa/disturbance_observer.hpp"

#include <algorithm>
#include <cmath>

#include "omnidwa/config/stack_settings.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa/state_prediction.hpp"

namespace omnidwa {

std::vector<std::string> DisturbanceParams::validate() const {
  return config::range_problems(*this, "robustness.disturbance");
}

void DisturbanceObserver::reset() {
  have_peak_ = false;
  peak_mps_ = 0.0;
  have_previous_ = false;
  have_raw_ = false;
  offset_W_ = Vec3::Zero();
  raw_previous_W_ = Vec3::Zero();
  noise_variance_ = 0.0;
}

void DisturbanceObserver::update(double t_s, const VehicleState& odometry, const CommandHistory& sent, double latency_s) {
  if (!params_.compensation) return;
  update_estimate(t_s, odometry, sent, latency_s);
  if (!std::isfinite(t_s)) return;
  const double c = compensation_W().norm();
  const bool expired = have_peak_ && !(t_s - peak_t_s_ <= params_.margin_memory_s);
  if (c > 0.0 && (!have_peak_ || expired || c >= peak_mps_)) {
    have_peak_ = true;
    peak_mps_ = c;
    peak_t_s_ = t_s;
  } else if (expired) {
    have_peak_ = false;
  }
}

double DisturbanceObserver::margin_m(double t_s) const {
  if (!params_.compensation || !have_peak_ || !(params_.margin_s > 0.0) || !(t_s - peak_t_s_ <= params_.margin_memory_s))
    return 0.0;
  return std::min(params_.margin_max_m, params_.margin_s * peak_mps_);
}

void DisturbanceObserver::update_estimate(double t_s, const VehicleState& odometry, const CommandHistory& sent,
                                          double latency_s) {
  if (!(std::isfinite(t_s) && all_finite(odometry.twist_B.v_B) && all_finite(odometry.T_W_B.q_W_B) && std::isfinite(latency_s))) {
    reset();
    return;
  }
  if (have_previous_ && t_s <= t_previous_s_) return;  // the same (repeated) message: nothing new
  const double t0 = t_previous_s_;
  const Vec3 v0 = v_previous_B_;
  const bool had_previous = have_previous_;
  have_previous_ = true;
  t_previous_s_ = t_s;
  v_previous_B_ = odometry.twist_B.v_B;
  if (!had_previous || t_s - t0 > params_.max_gap_s) {
    offset_W_ = Vec3::Zero();
    have_raw_ = false;
    return;
  }
  // The first-order loop carried from (t0, v0) to t_s through the commands in effect.
  const double tau = params_.tracking_time_constant_s;
  bool in_effect = false;  // a command was in effect at t0
  Vec3 c = Vec3::Zero();
  Vec3 v = v0;
  double t = t0;
  for (std::size_t i = 0; i < sent.size(); ++i) {
    const double effect = sent.time_s(i) + latency_s;
    if (effect <= t0) {
      c = sent.command(i).v_B, in_effect = true;
      continue;
    }
    if (effect >= t_s) break;
    if (!in_effect) return;  // no command known for the start of the interval: skip this one
    v = c + (v - c) * std::exp(-(effect - t) / tau);
    t = effect;
    c = sent.command(i).v_B;
  }
  if (!in_effect) return;
  v = c + (v - c) * std::exp(-(t_s - t) / tau);
  const double gain = 1.0 - std::exp(-(t_s - t0) / tau);
  const Vec3 raw_W = odometry.T_W_B.q_W_B * ((odometry.twist_B.v_B - v) / gain);
  offset_W_ += params_.filter_gain * (raw_W - offset_W_);
  if (have_raw_) {  // the residual's noise: half the squared change between two estimates, per axis
    const double sample = (raw_W - raw_previous_W_).squaredNorm() / 6.0;
    noise_variance_ += kNoiseGain * (sample - noise_variance_);
  }
  raw_previous_W_ = raw_W;
  have_raw_ = true;
}

double DisturbanceObserver::deadband_mps() const {
  // The filtered estimate's standard deviation per axis under white noise of the raw one.
  const double g = params_.filter_gain;
  const double sigma = std::sqrt(noise_variance_ * g / (2.0 - g));
  return params_.deadband_mps + params_.noise_factor * sigma;
}

Vec3 DisturbanceObserver::compensation_W() const {
  const double n = offset_W_.norm();
  const double db = deadband_mps();
  if (!params_.compensation || !(n > db)) return Vec3::Zero();
  const double m = std::min(n - db, params_.max_mps);
  return offset_W_ * (m / n);
}

Twist DisturbanceObserver::compensate(const Twist& planned_B, const Quat& q_W_B, const Limits& limits) const {
  const Vec3 d_W = compensation_W();
  if (d_W.isZero(0.0)) return planned_B;
  Twist out = planned_B;
  out.v_B -= q_W_B.conjugate() * d_W;
  for (int k = 0; k < 3; ++k) out.v_B[k] = std::clamp(out.v_B[k], -limits.velocity_max[k], limits.velocity_max[k]);
  return out;
}

}  // namespace omnidwa
