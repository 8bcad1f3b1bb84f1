#include "omnidwa/sim/vehicle_sim.hpp"
#include "omnidwa/validation.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "omnidwa/vehicle.hpp"

namespace omnidwa::sim {
namespace {


std::unique_ptr<Actuator> make_actuator(const VehicleSimParams& p) {
  if (p.kind == ActuatorKind::BoxWrench) return std::make_unique<BoxWrenchActuator>(p.box);
  return std::make_unique<RotorActuator>(p.rotors, p.allocator);
}

const VehicleSimParams& checked(const VehicleSimParams& p) {
  throw_if_invalid(p.validate(), "VehicleSimParams");
  return p;
}

}  // namespace

VehicleSimParams VehicleSimParams::omnicopter_default() { return VehicleSimParams{}; }

std::vector<std::string> VehicleSimParams::validate() const {
  std::vector<std::string> p = body.validate();
  if (kind == ActuatorKind::Rotors) {
    for (auto& e : validate_rotors(rotors)) p.push_back(std::move(e));
    for (auto& e : allocator.validate()) p.push_back(std::move(e));
  } else if (kind == ActuatorKind::BoxWrench) {
    for (auto& e : box.validate()) p.push_back(std::move(e));
  } else {
    p.push_back("kind must be Rotors or BoxWrench, got " + std::to_string(static_cast<int>(kind)));
  }
  for (auto& e : controller.validate()) p.push_back(std::move(e));
  if (controller_model)
    for (auto& e : controller_model->validate()) p.push_back("controller_model: " + e);
  if (!std::isfinite(physics_rate_hz) || physics_rate_hz < 500.0)
    p.push_back("physics_rate_hz must be finite and >= 500, got " + format_number(physics_rate_hz));
  else if (std::isfinite(controller.rate_hz) && controller.rate_hz > physics_rate_hz)
    p.push_back("controller.rate_hz must be <= physics_rate_hz (" + format_number(physics_rate_hz) +
                "), got " + format_number(controller.rate_hz));
  return p;
}

VehicleSimulator::VehicleSimulator(const VehicleSimParams& params)
    : params_(checked(params)),
      body_(params_.body),
      controller_(params_.controller, params_.controller_model.value_or(params_.body)),
      actuator_(make_actuator(params_)),
      dt_s_(1.0 / params_.physics_rate_hz) {
  reset(RigidBodyState{});
}

void VehicleSimulator::reset(const RigidBodyState& state, bool trim) {
  state_ = state;
  state_.T_W_B.q_W_B.normalize();
  command_ = state_.twist_B();
  controller_.reset();
  desired_ = trim ? controller_.trim_wrench(state_) : Wrench{};
  actuator_->reset(desired_);
  applied_ = actuator_->current_wrench_B();
  steps_ = 0;
  controller_ticks_ = 0;
  next_controller_step_ = 0;
  last_controller_step_ = 0;
  pending_steps_ = 0.0;
}

void VehicleSimulator::set_controller_params(const ControllerParams& params) {
  if (params.rate_hz != params_.controller.rate_hz)
    throw std::invalid_argument("VehicleSimulator::set_controller_params: rate_hz must stay " +
                                format_number(params_.controller.rate_hz) + ", got " + format_number(params.rate_hz));
  controller_.set_params(params);
  params_.controller = params;
}

void VehicleSimulator::advance(double duration_s) {
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) return;
  pending_steps_ += duration_s * params_.physics_rate_hz;
  const double whole = std::floor(pending_steps_ + 1e-9);
  pending_steps_ = std::max(0.0, pending_steps_ - whole);
  const auto n = static_cast<std::int64_t>(whole);
  const double ratio = params_.physics_rate_hz / params_.controller.rate_hz;
  for (std::int64_t k = 0; k < n; ++k) {
    if (steps_ >= next_controller_step_) {
      const double dt_c = static_cast<double>(steps_ - last_controller_step_) * dt_s_;
      desired_ = controller_.update(state_, command_, dt_c);
      if (vertical_priority_ != 1.0 || torque_priority_ != ThrustAllocator::kTorquePriority)
        actuator_->set_force_priority(state_.T_W_B.q_W_B.conjugate() * Vec3::UnitZ(), vertical_priority_, torque_priority_);
      last_controller_step_ = steps_;
      ++controller_ticks_;
      next_controller_step_ =
          static_cast<std::int64_t>(std::ceil(static_cast<double>(controller_ticks_) * ratio - 1e-9));
    }
    applied_ = actuator_->apply(desired_, dt_s_);
    state_ = body_.step(state_, applied_, dt_s_, disturbance_);
    ++steps_;
  }
}

}  // namespace omnidwa::sim
