#pragma once
// The simulated vehicle: rigid body + actuator + velocity controller on fixed schedules.
// Physics (RK4, rigid_body.hpp) steps at physics_rate_hz; the controller updates at its own
// rate_hz on the physics step whose start time first reaches each controller tick (integer
// step counting, no drift) and its wrench is held (zero-order hold) in between; the actuator
// (motor lag) advances every physics step.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "omnidwa/geometry.hpp"
#include "omnidwa/sim/actuators.hpp"
#include "omnidwa/sim/controller.hpp"
#include "omnidwa/sim/rigid_body.hpp"

namespace omnidwa::sim {

enum class ActuatorKind { Rotors, BoxWrench };

struct VehicleSimParams {
  RigidBodyParams body;
  ActuatorKind kind = ActuatorKind::Rotors;
  std::vector<RotorSpec> rotors = omnicopter_rotors();  //!< used when kind == Rotors
  AllocatorParams allocator;                             //!< used when kind == Rotors
  BoxWrenchParams box;                                   //!< used when kind == BoxWrench
  ControllerParams controller;
  //! What the controller believes about the body (feed-forward); unset = `body` exactly.
  std::optional<RigidBodyParams> controller_model;
  double physics_rate_hz = 1000.0;  //!< >= 500 and >= controller.rate_hz

  //! The paper's platform: 3 kg omnicopter, 8 unidirectional rotors, 250 Hz controller.
  static VehicleSimParams omnicopter_default();

  //! Every problem, each naming the field and its value; empty when usable.
  std::vector<std::string> validate() const;
};

class VehicleSimulator {
 public:
  //! Throws std::invalid_argument listing every problem of params.validate(). Starts at
  //! reset(RigidBodyState{}) (origin, level, at rest, trimmed hover).
  explicit VehicleSimulator(const VehicleSimParams& params);

  //! Time 0, state `state`, integrators cleared, command = the state's own twist (the
  //! disturbance is kept). With `trim` the actuator starts producing the controller's
  //! zero-acceleration wrench for `state` (steady hover / steady motion); without, it
  //! starts at zero thrust.
  void reset(const RigidBodyState& state, bool trim = true);

  //! The body twist the controller tracks from its next update on (held until changed).
  void set_command(const Twist& command_B) { command_ = command_B; }
  //! External force / torque / wind, held until changed.
  void set_disturbance(const Disturbance& d) { disturbance_ = d; }
  //! A lost rotor (issue 15, Actuator::fail_rotor); false for a wrench-level actuator or a bad index.
  bool fail_rotor(int index, bool detected) { return actuator_->fail_rotor(index, detected); }
  //! VelocityController::set_params (throws for invalid params; rate_hz must stay the same).
  void set_controller_params(const ControllerParams& params);
  //! From now on, at every controller update, the allocation weighs the force along world up
  //! `weight` times the other force axes (Actuator::set_force_priority with world up in B;
  //! effective only with a detected lost rotor), and the torque `torque_weight` times.
  //! weight 1 = off (the default).
  void set_vertical_priority(double weight, double torque_weight = ThrustAllocator::kTorquePriority) {
    vertical_priority_ = weight, torque_priority_ = torque_weight;
  }

  //! Advances by duration_s [s] in whole physics steps; a remainder below one step carries
  //! over to the next call (so advance(1/physics_rate_hz) is exactly one step). Negative or
  //! non-finite durations do nothing. Deterministic; no allocation, no throw.
  void advance(double duration_s);

  const RigidBodyState& state() const { return state_; }
  double time_s() const { return static_cast<double>(steps_) * dt_s_; }
  std::int64_t physics_steps() const { return steps_; }
  double physics_dt_s() const { return dt_s_; }
  const Twist& command() const { return command_; }
  //! The controller's wrench currently held.
  const Wrench& desired_wrench_B() const { return desired_; }
  //! The wrench the actuator produced over the last physics step (its mean).
  const Wrench& applied_wrench_B() const { return applied_; }
  //! Whether the actuator could not produce the held wrench.
  bool actuator_saturated() const { return actuator_->saturated(); }
  std::span<const double> rotor_thrusts_N() const { return actuator_->rotor_thrusts_N(); }

  const Actuator& actuator() const { return *actuator_; }
  const VelocityController& controller() const { return controller_; }
  const RigidBody& body() const { return body_; }
  const VehicleSimParams& params() const { return params_; }

 private:
  VehicleSimParams params_;
  RigidBody body_;
  VelocityController controller_;
  std::unique_ptr<Actuator> actuator_;
  double dt_s_;
  RigidBodyState state_;
  Twist command_;
  Disturbance disturbance_;
  Wrench desired_, applied_;
  std::int64_t steps_ = 0;
  std::int64_t controller_ticks_ = 0;      // updates done since reset
  std::int64_t next_controller_step_ = 0;  // physics step of the next update
  std::int64_t last_controller_step_ = 0;
  double pending_steps_ = 0.0;             // fractional steps carried between advance() calls
  double vertical_priority_ = 1.0;         // set_vertical_priority
  double torque_priority_ = ThrustAllocator::kTorquePriority;
};

}  // namespace omnidwa::sim
