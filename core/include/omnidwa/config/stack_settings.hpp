#pragma once
// The description (config/setting.hpp) of the AutonomyStack's input guards (state_prediction.hpp):
// the scenario block `robustness:`. latency_s is not a setting: the caller knows it (the
// simulator takes simulation.latency.fixed_s).
#include "omnidwa/config/setting.hpp"
#include "omnidwa/state_prediction.hpp"

namespace omnidwa {

template <class V>
void describe(DisturbanceParams& c, V& v) {
  using config::Range;
  v.flag("compensation", c.compensation,
         "estimate the velocity offset an external force (wind) causes from the odometry and the commands sent (a "
         "first-order velocity loop), and send the planned command minus it, so the vehicle flies the rollout the "
         "planner checked (docs/reliability.md); off: the paper");
  v.number("tracking_time_constant_s", c.tracking_time_constant_s, Range::in(1e-3, 10.0), "s",
           "the time constant of the vehicle's velocity loop (the simulator's controller: 1/7 s)");
  v.number("deadband_mps", c.deadband_mps, Range::in(0.0, 10.0), "m/s",
           "the dead band's fixed part (the model's error): an estimated offset within the dead band is not "
           "compensated; above it, the excess");
  v.number("noise_factor", c.noise_factor, Range::in(0.0, 100.0), "",
           "the dead band's noise part: this many standard deviations of the filtered estimate, measured online "
           "(noisy odometry widens the dead band)");
  v.number("filter_gain", c.filter_gain, Range::positive_at_most(1.0), "",
           "weight of the newest estimate in the low-pass filter (1 = none)");
  v.number("max_mps", c.max_mps, Range::in(0.0, 10.0), "m/s", "the largest compensation");
  v.number("max_gap_s", c.max_gap_s, Range::positive_at_most(1e3), "s",
           "odometry messages further apart than this restart the estimate");
}

template <class V>
void describe(StatePredictionParams& c, V& v) {
  using config::Range;
  v.flag("latency_compensation", c.latency_compensation,
         "plan from the state predicted for the time the command takes effect (the odometry carried forward by the known "
         "latency, simulation.latency.fixed_s, under the commands in flight); off: the paper");
  v.number("odometry_timeout_s", c.odometry_timeout_s, Range::positive_at_most(1e3), "s",
           "odometry older than this at a planning cycle counts as lost");
  v.choice("odometry_loss", c.odometry_loss, {{"brake", OdometryLoss::Brake}, {"continue", OdometryLoss::Continue}},
           "odometry lost: brake (command the zero twist: brake to a hover until it returns) or continue (plan from the "
           "stale odometry, the paper)");
  v.group("disturbance", c.disturbance, "disturbance compensation (DisturbanceParams, disturbance_observer.hpp)");
}

}  // namespace omnidwa
