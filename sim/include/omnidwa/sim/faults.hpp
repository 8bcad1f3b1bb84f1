#pragma once
// Fault injection for closed-loop trials (issue 15): the scenario block `faults:`. Every fault
// is off by default (all zero / rotor -1), and then the trial is bit for bit the same as
// without this block. Every random draw comes from the FaultInjector's own generators, seeded
// from the trial seed (one stream per kind of fault, so turning one fault on does not change
// the draws of another, nor the depth camera's noise).
//
// What each fault does (the simulator's side; the planner's answers are in
// state_prediction.hpp and unknown_obstacles.hpp):
//   odometry  the planner's odometry (not the flight controller's state, which stays true:
//             it models a VIO/mocap stream feeding the planner): Gaussian noise per message
//             (position per world axis, attitude as a small rotation per body axis, linear
//             velocity per body axis) plus constant biases; dropouts: at each planning cycle a
//             dropout starts with dropout_probability and lasts dropout_duration_s, during
//             which no odometry arrives (the stack keeps the last one and its stamp).
//   camera    each depth frame is dropped with drop_fraction; every frame that is kept is
//             delivered delay_s after its capture (stamped with its capture time). Depth noise
//             itself is perception.camera_params.noise_stddev_m / noise_per_m2.
//   latency   latency spikes: each command, with spike_probability, takes spike_s longer than
//             simulation.latency to take effect. A command that arrives after a newer one has
//             taken effect is discarded (the vehicle never goes back to an older command).
//   gusts     wind gusts as a disturbance on the rigid body: gusts start as a Poisson process
//             of rate_hz (the next onset drawn when a gust ends), each blowing horizontally in a uniformly random direction with a
//             1 - cos profile of peak speed_mps over duration_s; the air velocity w(t) enters
//             the body's linear drag (rigid_body.hpp) and a quadratic drag force
//             drag_N_per_mps2 |w| w on the body's frontal area (0.5 rho C_d A).
//   rotor     rotor `rotor` (0-based) stops producing thrust at time_s; with `detected` the
//             thrust allocation knows it and redistributes the wrench to the remaining rotors
//             (the octocopter is over-actuated), without it the allocator keeps commanding
//             the dead rotor. Detected (and `attitude` not none), the vehicle's fault-tolerant
//             mode (RotorFaultResponse below) turns it to an attitude at which the remaining
//             rotors can hover and holds it: the allocation weighs world-up force above the
//             other force axes, the turn is rate limited and the vehicle holds its height
//             (climbing back, never descending) until the attitude has settled; then it flies
//             the planner's linear velocity and rate about world up (the other angular rates
//             are the attitude hold's). The planner is told (planner_reference): its tilt
//             envelope is measured from that attitude and the path's orientations are
//             re-expressed for it (reexpress_path).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "omnidwa/geometry.hpp"
#include "omnidwa/global_path.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa/sampler.hpp"  // Rng
#include "omnidwa/sim/actuators.hpp"
#include "omnidwa/sim/rigid_body.hpp"
#include "omnidwa/sim/vehicle_sim.hpp"

namespace omnidwa::sim {

struct OdometryFaultSpec {
  double position_noise_m = 0.0;      //!< std dev per world axis
  double attitude_noise_deg = 0.0;    //!< std dev of a small rotation per body axis
  double velocity_noise_mps = 0.0;    //!< std dev per body axis (linear velocity)
  Vec3 position_bias_m = Vec3::Zero();   //!< constant offset in W
  Vec3 attitude_bias_deg = Vec3::Zero(); //!< constant rotation vector in B (roll, pitch, yaw) [deg]
  Vec3 velocity_bias_mps = Vec3::Zero(); //!< constant offset in B
  double dropout_probability = 0.0;   //!< per planning cycle: a dropout starts
  double dropout_duration_s = 0.5;    //!< how long no odometry arrives
  bool active() const;
};

struct CameraFaultSpec {
  double drop_fraction = 0.0;  //!< chance that a frame is lost
  double delay_s = 0.0;        //!< every kept frame arrives this long after capture
  bool active() const { return drop_fraction > 0.0 || delay_s > 0.0; }
};

struct LatencyFaultSpec {
  double spike_probability = 0.0;  //!< per command
  double spike_s = 0.0;            //!< extra latency of a spiked command
  bool active() const { return spike_probability > 0.0 && spike_s > 0.0; }
};

struct GustFaultSpec {
  double speed_mps = 0.0;        //!< peak air speed of a gust
  double duration_s = 2.0;       //!< length of a gust (1 - cos profile)
  double rate_hz = 0.2;          //!< mean gust onsets per second (Poisson)
  double drag_N_per_mps2 = 0.5;  //!< quadratic drag 0.5 rho C_d A [N / (m/s)^2]
  bool active() const { return speed_mps > 0.0 && rate_hz > 0.0; }
};

//! The attitude the fault-tolerant mode holds after a detected rotor loss.
enum class FaultTolerantAttitude {
  MaxMargin,  //!< the largest wrench margin around hover (max_margin_up_B): the default
  MinTilt,    //!< the smallest tilt with 1.1 x the weight (fault_tolerant_up_B; round 2)
  None,       //!< no fault-tolerant mode: only the allocation's redistribution (torque first)
};

struct RotorFaultSpec {
  int rotor = -1;         //!< 0-based rotor that fails; -1 = none
  double time_s = 5.0;    //!< when it fails
  bool detected = true;   //!< the allocator knows (redistributes) or keeps commanding it
  // The fault-tolerant mode (detected only; scenario_settings.hpp has the ranges).
  FaultTolerantAttitude attitude = FaultTolerantAttitude::MaxMargin;
  double turn_rate_deg_s = 360.0;   //!< rate limit of the turn to the attitude; 0 = none (round 2)
  //! From the loss on, the velocity controller's angular acceleration bound and rate gain
  //! (ControllerParams max_angular_accel_radps2, kp_angular_per_s); 0 = unchanged (7, 7).
  double turn_accel_radps2 = 40.0;
  double turn_rate_gain_per_s = 20.0;
  double vertical_priority = 1.0;   //!< allocation weight of world-up force over the other force axes; 1 = none
  double torque_priority = 300.0;   //!< allocation weight of torque over force (ThrustAllocator; round 2: 3)
  bool hold_while_turning = true;   //!< hold the height (no descent) and ignore the planner until settled
  double settle_deg = 5.0;          //!< settled: within this of the attitude (and its rate below 0.2 rad/s)
  //! max_margin with a depth camera: the optical axis at most this far from the horizon.
  double camera_elevation_max_deg = 20.0;
  bool planner_reference = true;    //!< tell the planner: tilt envelope from the attitude, path re-expressed
  bool active() const { return rotor >= 0; }
};

struct FaultSpec {
  OdometryFaultSpec odometry;
  CameraFaultSpec camera;
  LatencyFaultSpec latency;
  GustFaultSpec gusts;
  RotorFaultSpec rotor;
  bool active() const;
  //! Range problems (scenario_settings.hpp), each naming the field ("faults.odometry...").
  std::vector<std::string> validate() const;
};

//! After a detected rotor loss the eight-rotor omnicopter no longer positively spans the wrench
//! space: with 7 fixed unidirectional rotors it can hover only at some attitudes (not level:
//! with rotor 0 lost, level hover leaves a wrench residual of ~10 N). The fault-tolerant mode
//! therefore holds an attitude at which the remaining rotors can hover: the direction of world
//! up in B (`up_B`) with the smallest tilt from body z among those where hover_margin x the
//! weight is produced exactly (a grid search over directions within 90 deg of body z, 2 deg
//! steps; none found: body z). Deterministic; allocates (call it once, at the failure).
Vec3 fault_tolerant_up_B(const ThrustAllocator& allocator, double mass_kg, double gravity_mps2, double hover_margin = 1.1);

//! The wrench margin of `w` (issue 15): the distance from w to the boundary of the set of
//! wrenches the allocator's usable rotors (not disabled) can produce with thrusts in
//! [0, max], in the metric |(dF, dtau / torque_arm_m)| (torque as the force at that arm);
//! negative: w is outside (by that much). Exact: that set is a zonotope, whose facets are
//! spanned by 5 of the rotors' scaled columns. Allocates; -inf with fewer than 6 usable rotors
//! or an allocation matrix of rank < 6.
double wrench_margin(const ThrustAllocator& allocator, const Wrench& w, double torque_arm_m = 0.45);

//! The fault-tolerant attitude with the largest margin: the direction of world up in B whose
//! hover wrench (m g up_B, zero torque) has the largest wrench_margin (a grid over the whole
//! sphere of directions, 2 deg steps, then +-2 deg around the best in 0.1 deg steps; the first
//! maximum). For the omnicopter with rotor 0 out: 118.6 deg from body z, margin 15.6 N (force
//! alone: 22.9 N, i.e. 7.6 m/s^2 in any direction), where the smallest hover-capable tilt
//! (fault_tolerant_up_B, 56 deg) has 0.02 N.
//! With camera_axis_B (unit, in B) only attitudes that keep it within camera_elevation_max_rad
//! of the horizon are searched (a forward depth camera must still see ahead: with rotor 1, 2,
//! 5 or 6 out the unconstrained best points it 54 deg up or down); none of them: unconstrained.
//! Deterministic; allocates (call it once, at the failure).
Vec3 max_margin_up_B(const ThrustAllocator& allocator, double mass_kg, double gravity_mps2, double torque_arm_m = 0.45,
                     const Vec3* camera_axis_B = nullptr, double camera_elevation_max_rad = kPi / 2);

//! The command the fault-tolerant mode gives the velocity controller: the planner's linear
//! velocity and its rate about world up, plus a proportional tilt correction that turns the
//! body until world up is at up_B in B (omega += gain (up_B x u), u = world up in B).
//! max_rate_radps > 0 limits the correction's rate (same axis, norm min(max, gain angle)).
Twist fault_tolerant_command(const Twist& command_B, const Quat& q_W_B, const Vec3& up_B, double gain_per_s = 3.0,
                             double max_rate_radps = 0.0);

//! The level frame N of the fault-tolerant attitude, as q_B_N: z_N = up_B, x_N = body x
//! projected off up_B (the camera's horizontal heading; body y if x is along up_B).
Quat fault_tolerant_frame(const Vec3& up_B);

//! The path with every waypoint orientation q re-expressed for a vehicle that holds up_B up:
//! q * q_B_N^-1 (fault_tolerant_frame), so a level waypoint asks for the fault-tolerant
//! attitude with the waypoint's heading on the camera's horizontal direction. Positions kept.
GlobalPath reexpress_path(const GlobalPath& path, const Vec3& up_B);

//! The vehicle's fault-tolerant mode after a detected rotor loss (issue 15), per physics step:
//! turns to up_B (rate limited: spec.turn_rate_deg_s, gain 3/s near the end), and while
//! turning (spec.hold_while_turning, until within settle_deg with a tilt rate below 0.2
//! rad/s) flies a hover that climbs back to the height of the loss (v_W = (0, 0, min(0.5,
//! 2 (z0 - z))), never down); after that the planner's linear velocity and its rate about
//! world up (fault_tolerant_command). No allocation.
class RotorFaultResponse {
 public:
  RotorFaultResponse(const RotorFaultSpec& spec, const Vec3& up_B, const RigidBodyState& at_loss);
  Twist command(const Twist& planner_B, const RigidBodyState& state);
  bool settled() const { return settled_; }
  const Vec3& up_B() const { return up_B_; }
  static constexpr double kTurnGain_per_s = 3.0;
  static constexpr double kSettleRate_radps = 0.2;
  static constexpr double kHoldGain_per_s = 2.0;
  static constexpr double kMaxClimb_mps = 0.5;

  //! Starts the mode on `vehicle` just after its rotor spec.rotor failed (detected): picks the
  //! attitude (spec.attitude; null for None or a wrench-level actuator), sets the allocation's
  //! priorities (vertical_priority, torque_priority) and the controller's turn gains
  //! (turn_accel_radps2, turn_rate_gain_per_s). camera_axis_B: the depth camera's optical axis
  //! in B, if the vehicle flies with one (spec.camera_elevation_max_deg). The caller sends
  //! command() every physics step.
  static std::optional<RotorFaultResponse> engage(VehicleSimulator& vehicle, const RotorFaultSpec& spec,
                                                  const Vec3* camera_axis_B = nullptr);

 private:
  RotorFaultSpec spec_;
  Vec3 up_B_;
  double z_hold_m_;
  bool settled_ = false;
};

//! The fault generators of one trial. Deterministic for a spec and seed; no allocation per call.
class FaultInjector {
 public:
  FaultInjector(const FaultSpec& spec, std::uint64_t trial_seed);

  //! One odometry message at t_s (a planning cycle) from the true state: false during a
  //! dropout (nothing arrives; `out` untouched), else true with the corrupted state in `out`.
  //! Draws only when the odometry faults are on.
  bool odometry(double t_s, const VehicleState& truth, VehicleState& out);
  //! Whether the frame captured now is lost.
  bool drop_frame();
  //! The extra latency of the command issued now [s] (0 or spike_s).
  double latency_spike_s();
  //! The gust disturbance at t_s (call with non-decreasing t); zero when gusts are off.
  Disturbance disturbance(double t_s);
  //! The air velocity of the gusts at the last disturbance() call [m/s] (for tests and logs).
  const Vec3& gust_wind_W() const { return wind_W_; }
  const FaultSpec& spec() const { return spec_; }

 private:
  FaultSpec spec_;
  Rng odometry_rng_, dropout_rng_, frame_rng_, latency_rng_, gust_rng_;
  double dropout_until_s_ = -1.0;
  // gusts: the current gust [start, start + duration) and the next onset
  double gust_start_s_ = -1.0;
  Vec3 gust_dir_W_ = Vec3::UnitX();
  double next_gust_s_ = 0.0;
  Vec3 wind_W_ = Vec3::Zero();
};

}  // namespace omnidwa::sim
