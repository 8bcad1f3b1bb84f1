#include "omnidwa/state_prediction.hpp"

#include <cmath>

#include "omnidwa/config/stack_settings.hpp"
#include "omnidwa/validation.hpp"

namespace omnidwa {

const char* to_string(OdometryLoss a) {
  switch (a) {
    case OdometryLoss::Continue: return "continue";
    case OdometryLoss::Brake: return "brake";
  }
  return "?";
}

std::vector<std::string> StatePredictionParams::validate() const {
  std::vector<std::string> p = config::range_problems(*this, "robustness");
  for (auto& e : disturbance.validate()) p.push_back(std::move(e));
  if (!(std::isfinite(latency_s) && latency_s >= 0.0 && latency_s <= 10.0))
    p.push_back("robustness.latency_s must be in [0, 10], got " + format_number(latency_s));
  return p;
}

void CommandHistory::push(double t_s, const Twist& command_B) {
  entries_[head_] = {t_s, command_B};
  head_ = (head_ + 1) % kCapacity;
  if (size_ < kCapacity) ++size_;
}

VehicleState predict_state(const VehicleState& odometry, double t_odometry_s, double t_target_s,
                           const CommandHistory& history, double latency_s) {
  if (!(std::isfinite(t_odometry_s) && std::isfinite(t_target_s) && std::isfinite(latency_s)) ||
      !(t_target_s > t_odometry_s))
    return odometry;
  VehicleState s = odometry;
  double t = t_odometry_s;
  Twist current = odometry.twist_B;  // measured: the vehicle tracks what is already in effect
  for (std::size_t i = 0; i < history.size() && t < t_target_s; ++i) {
    const double effect = history.time_s(i) + latency_s;
    // In effect before the odometry was measured: the measured twist covers it. (A command
    // taking effect at the odometry's time itself takes over from there: the odometry is
    // measured before it acts.)
    if (effect < t - 1e-9) continue;
    const double until = std::min(effect, t_target_s);
    s.T_W_B = integrate_twist(s.T_W_B, current, until - t);
    t = until;
    if (effect <= t_target_s) current = history.command(i);
  }
  if (t < t_target_s) s.T_W_B = integrate_twist(s.T_W_B, current, t_target_s - t);
  s.T_W_B.q_W_B.normalize();
  s.twist_B = current;
  return s;
}

}  // namespace omnidwa
