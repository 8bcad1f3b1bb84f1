#pragma once
// Disturbance compensation (issue 15, beyond the paper): the AutonomyStack estimates how far
// an external force (wind) pushes the vehicle off the velocity it was commanded, and sends
// the command minus that offset, so the vehicle flies the rollout the planner checked.
//
// Why: the planner's rollouts assume the commanded twist is flown (eq. 1 is tested on them).
// A steady force F on a velocity-tracking vehicle leaves a velocity offset D (for a
// proportional loop of time constant tau: D = F/m tau, 0.14 m/s for the 3 N of a 2 m/s gust
// on 3 kg with the simulator's 7/s loop). The planner never sees it: every cycle a rollout
// that keeps its clearance in the planner's model loses D * period in reality (3 cm per 5 Hz
// cycle), and inside the inflation margin the margin recovery only asks a rollout not to come
// closer IN THE MODEL, so the vehicle is pushed into the obstacle (docs/reliability.md).
// A larger (isotropic) inflation delays that but does not stop it; knowing D and its
// direction does.
//
// The estimate: the vehicle's velocity loop is modelled as first order per body axis,
//   v_B' = (c_B - v_B) / tau + a_d,
// with c_B the command in effect (the commands SENT, each from its time + the known latency).
// Between two odometry messages (t0, v0) and (t1, v1) the model without a disturbance predicts
// v_exp = v0 carried through each command's interval (v <- c + (v - c) exp(-dt / tau)); a
// constant a_d adds exactly a_d tau (1 - exp(-(t1 - t0) / tau)) to it, whatever the commands
// were. So the residual r = v1 - v_exp gives the steady offset D = a_d tau = r / (1 - exp(-(t1 -
// t0) / tau)) (B, turned into W with the odometry's attitude). D_raw is low-pass filtered
// (D <- D + filter_gain (D_raw - D)); the compensation is D shrunk by the dead band and capped
// at max_mps. The dead band is deadband_mps (the model's error) plus noise_factor standard
// deviations of the filtered estimate, measured online (an average over ~10 cycles of half
// the squared change between consecutive raw estimates): noisy odometry (0.05 m/s velocity
// noise gives raw estimates of ~0.07 m/s noise per axis) widens it instead of being sent to
// the vehicle; the command sent is the planned body
// twist with v_B - R^T D_comp (clamped to the vehicle's velocity limits), the angular part
// unchanged. The model ignores the controller's integrator and acceleration saturation and the
// motor lag: on the unfaulted scenarios the residual stays below 0.04 m/s (D < 0.054 m/s
// before the filter), which the dead band mostly absorbs.
//
// An odometry message with the stamp of the previous one (a dropout repeats it) adds nothing;
// a gap longer than max_gap_s, a non-finite message or a missing command restarts the
// estimate from the next message. No allocation, no throw.
#include <string>
#include <vector>

#include "omnidwa/geometry.hpp"
#include "omnidwa/vehicle.hpp"

namespace omnidwa {

class CommandHistory;  // state_prediction.hpp
struct VehicleState;   // planner.hpp

struct DisturbanceParams {
  //! Estimate the velocity offset a disturbance causes and subtract it from the command sent
  //! (issue 15): removes the gust collisions of scenarios/faults/default_gusts_2.yaml (15/20
  //! -> 20/20). On by default since the evasion changes of round 2 session 5 (through_cpa,
  //! safety_margin_m) removed the threat collisions its small corrections used to expose
  //! (docs/reliability.md); false = the paper (the command as planned).
  bool compensation = true;
  //! tau: the time constant of the vehicle's velocity loop [s] (the simulator's 7/s: 1/7 s).
  double tracking_time_constant_s = 1.0 / 7.0;
  //! The dead band's fixed part [m/s] (the model's error): |D| up to the dead band is not
  //! compensated; above it, the excess is.
  double deadband_mps = 0.02;
  //! The dead band's noise part: this many standard deviations of the filtered estimate, from
  //! the measured noise of the raw estimates (odometry velocity noise).
  double noise_factor = 3.0;
  //! Weight of the newest estimate in the low-pass filter (1 = no filter).
  double filter_gain = 0.7;
  //! The largest compensation [m/s].
  double max_mps = 0.5;
  //! Two odometry messages further apart than this [s] restart the estimate.
  double max_gap_s = 1.0;
  std::vector<std::string> validate() const;
};

class DisturbanceObserver {
 public:
  explicit DisturbanceObserver(DisturbanceParams params = {}) : params_(params) {}
  const DisturbanceParams& params() const { return params_; }
  //! Forgets the estimate and the previous odometry.
  void reset();
  //! One odometry message (stamp t_odometry_s, twist in B) and the commands sent so far
  //! (`sent`: each took effect latency_s after its time). Updates the estimate (file comment).
  void update(double t_odometry_s, const VehicleState& odometry, const CommandHistory& sent, double latency_s);
  //! The filtered offset D [m/s, W] (before the dead band).
  const Vec3& offset_W() const { return offset_W_; }
  //! The dead band in use: deadband_mps + noise_factor x the filtered estimate's noise [m/s].
  double deadband_mps() const;
  //! The compensation applied: D shrunk by the dead band and capped [m/s, W].
  Vec3 compensation_W() const;
  //! The command to send for the planned body twist at attitude q_W_B: v_B minus the
  //! compensation in B, each axis clamped to +-limits.velocity_max (a compensation of zero:
  //! the planned twist unchanged, bit for bit).
  Twist compensate(const Twist& planned_B, const Quat& q_W_B, const Limits& limits) const;

 private:
  DisturbanceParams params_;
  bool have_previous_ = false;
  double t_previous_s_ = 0.0;
  Vec3 v_previous_B_ = Vec3::Zero();
  Vec3 offset_W_ = Vec3::Zero();
  // The raw estimates' noise: an exponential average (weight kNoiseGain, ~10 cycles) of half
  // the squared change between consecutive raw estimates, per axis [(m/s)^2].
  static constexpr double kNoiseGain = 0.1;
  bool have_raw_ = false;
  Vec3 raw_previous_W_ = Vec3::Zero();
  double noise_variance_ = 0.0;
};

}  // namespace omnidwa
