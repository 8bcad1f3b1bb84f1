#pragma once
// What the AutonomyStack does with late or missing odometry (issue 15, beyond the paper; the
// paper plans from the odometry as it comes):
//
// Latency compensation: a command computed at t takes effect at t + L (L: the known command
// latency). With latency_compensation on, the stack plans from the state PREDICTED for the
// time the command takes effect: the odometry (stamped t_o) is carried forward to t + L under
// the twists the vehicle will be flying over [t_o, t + L] - its measured twist until the first
// command still in flight takes effect, then each command the stack issued in (t_o - L, t)
// from its own effect time on (exact constant-twist SE(3) motion, geometry.hpp's
// integrate_twist). The predicted twist is the last command issued (what the vehicle tracks
// when the new command arrives). Perfect tracking is assumed; the controller's lag and
// disturbances are the error of the prediction. L = 0: the odometry unchanged (bit for bit).
//
// Odometry watchdog: when the newest odometry is older than odometry_timeout_s at a planning
// cycle, the stack does not plan; with OdometryLoss::Brake it commands the zero twist (the
// velocity controller brakes the vehicle to a hover where it is: without a position fix,
// the one command whose outcome does not depend on where the vehicle is), with
// OdometryLoss::Continue it plans from the old odometry as if it were current (the paper).
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "omnidwa/disturbance_observer.hpp"
#include "omnidwa/geometry.hpp"
#include "omnidwa/planner.hpp"

namespace omnidwa {

enum class OdometryLoss {
  Continue,  //!< plan from the stale odometry as if it were current (the paper)
  Brake,     //!< command the zero twist (brake to a hover) until odometry returns
};
const char* to_string(OdometryLoss a);

struct StatePredictionParams {
  //! Plan from the state predicted for the time the command takes effect (t + latency_s).
  bool latency_compensation = true;
  //! The known command latency L [s] (the time from plan() to the command taking effect);
  //! set by the caller (the simulator: simulation.latency.fixed_s). 0 = nothing to compensate.
  double latency_s = 0.0;
  //! Odometry older than this at a planning cycle counts as lost [s].
  double odometry_timeout_s = 0.3;
  OdometryLoss odometry_loss = OdometryLoss::Brake;
  //! Disturbance compensation (disturbance_observer.hpp): the scenario block
  //! robustness.disturbance.
  DisturbanceParams disturbance;
  std::vector<std::string> validate() const;
};

//! The commands the stack issued, with the times they were computed (a fixed-capacity ring:
//! no allocation after construction; the oldest entries are overwritten).
class CommandHistory {
 public:
  static constexpr std::size_t kCapacity = 256;
  void clear() { size_ = 0; }
  void push(double t_s, const Twist& command_B);
  std::size_t size() const { return size_; }
  //! i = 0 is the oldest kept entry.
  double time_s(std::size_t i) const { return entries_[index(i)].t_s; }
  const Twist& command(std::size_t i) const { return entries_[index(i)].command; }

 private:
  struct Entry {
    double t_s = 0.0;
    Twist command;
  };
  std::size_t index(std::size_t i) const { return (head_ + kCapacity - size_ + i) % kCapacity; }
  std::array<Entry, kCapacity> entries_{};
  std::size_t head_ = 0;  // next write
  std::size_t size_ = 0;
};

//! The state at t_target_s predicted from `odometry` (measured at t_odometry_s) and the
//! commands of `history` (each takes effect latency_s after its time), as the file comment
//! says. t_target_s <= t_odometry_s or non-finite inputs: `odometry` unchanged. No allocation.
VehicleState predict_state(const VehicleState& odometry, double t_odometry_s, double t_target_s,
                           const CommandHistory& history, double latency_s);

}  // namespace omnidwa
