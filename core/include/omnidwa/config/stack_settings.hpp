#pragma once
// The description (config/setting.hpp) of the AutonomyStack's input guards (state_prediction.hpp):
// the scenario block `robustness:`. latency_s is not a setting: the caller knows it (the
// simulator takes simulation.latency.fixed_s).
#include "omnidwa/config/setting.hpp"
#include "omnidwa/state_prediction.hpp"

namespace omnidwa {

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
}

}  // namespace omnidwa
