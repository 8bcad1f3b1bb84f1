#pragma once
// Actuators: what turns a desired body wrench into the wrench actually produced.
//
// The paper's platform has eight fixed, unidirectional rotors (thrust >= 0 only). Rotor i
// at position r_i with unit thrust direction d_i, thrust f_i and signed drag-torque
// coefficient k_i produces force f_i d_i and torque f_i (r_i x d_i + k_i d_i) about the body
// origin, so the body wrench is A f with the 6 x n allocation matrix
//   A = [ d_1 ... d_n ; r_1 x d_1 + k_1 d_1 ... r_n x d_n + k_n d_n ].
// Each rotor's thrust follows its command with a first-order lag (time constant tau_i).
// The default rotor set and its measured margins are documented in docs/simulator.md.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "omnidwa/sim/omnicopter.hpp"
#include "omnidwa/sim/rigid_body.hpp"

namespace omnidwa::sim {

//! Largest rotor count the allocator supports (fixed-capacity storage, no heap).
inline constexpr int kMaxRotors = 12;

using AllocationMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxRotors>;

struct RotorSpec {
  Vec3 position_B = Vec3::Zero();      //!< rotor centre [m]
  Vec3 thrust_dir_B = Vec3::UnitZ();   //!< unit direction of the force on the body
  //! Thrust range is [0, max_thrust_N].
  double max_thrust_N = omnicopter::kRotorMaxThrust_N;
  //! First-order motor lag; 0 = instantaneous.
  double time_constant_s = omnicopter::kRotorTimeConstant_s;
  //! Signed: drag torque = torque_coeff_m * thrust * d.
  double torque_coeff_m = omnicopter::kRotorTorqueCoeff_m;

  std::vector<std::string> validate() const;
};

//! The default omnicopter's rotors, from the shared definition (omnicopter.hpp): 8 rotors
//! 0.45 m from the centre at azimuths 22.5 + 45 k deg, z = +0.10 m (k even) / -0.10 m (k odd);
//! directions d_k = (u_k e_z + sqrt(2) s_k t_k) / sqrt(3) with t_k the tangent at azimuth k,
//! u = (+ + - - + + - -), s = (+ - - + + - - +): 54.74 deg from body z; 37 N, 30 ms,
//! drag-torque coefficient -+0.016 m. Table and measured margins: docs/simulator.md.
std::vector<RotorSpec> omnicopter_rotors();

//! Problems of a rotor set: count in [1, kMaxRotors], each spec valid, allocation matrix of
//! rank 6 and thrust directions that positively span all of R^6 (unidirectional rotors can
//! then produce every small wrench around zero thrust). Each message names the field.
std::vector<std::string> validate_rotors(const std::vector<RotorSpec>& rotors);

//! A for `rotors` (columns as in the header comment). Requires 1..kMaxRotors rotors.
AllocationMatrix allocation_matrix(const std::vector<RotorSpec>& rotors);

struct AllocatorParams {
  //! Weight eps of eps ||f||^2 added to ||A f - w||^2 [(N or N m)^2 / N^2]: makes the
  //! problem strictly convex, so among exact allocations the least-squares-thrust one is
  //! returned. Its bias on the residual is ~ eps |w| / sigma_min(A)^2 (1e-8 N here).
  double thrust_regularization = 1e-10;
  //! The result counts as saturated when |A f - w| > saturation_tolerance * (1 + |w|).
  double saturation_tolerance = 1e-6;
  int max_iterations = 64;  //!< active-set iterations (each one QR of <= 18 x 12)

  std::vector<std::string> validate() const;
};

struct AllocationResult {
  double residual_norm = 0.0;  //!< |A f - w|, force and torque stacked [N, N m]
  bool saturated = false;      //!< desired wrench not produced (see saturation_tolerance)
  bool converged = true;       //!< false: iteration cap hit, f is feasible but not optimal
  int iterations = 0;
};

//! Bounded-variable least squares: f = argmin ||A f - w||^2 + eps ||f||^2 subject to
//! 0 <= f_i <= max_thrust_i, by an exact primal active-set method (start: the unconstrained
//! solution clipped into the box). Deterministic; no allocation per call; bounded iterations.
class ThrustAllocator {
 public:
  //! Throws std::invalid_argument if the rotor count or a RotorSpec or `params` is invalid.
  //! (Rank and positive span are validate_rotors' job; VehicleSimParams::validate calls it.)
  explicit ThrustAllocator(const std::vector<RotorSpec>& rotors, const AllocatorParams& params = {});

  //! Writes rotor_count() thrusts [N] into thrusts_N (its size must be rotor_count()).
  //! A non-finite wrench yields zero thrust, saturated = true, converged = false.
  AllocationResult allocate(const Wrench& desired_B, std::span<double> thrusts_N) const;

  //! The wrench A f produced by thrusts_N (size rotor_count()).
  Wrench wrench(std::span<const double> thrusts_N) const;

  int rotor_count() const { return n_; }
  const AllocationMatrix& matrix() const { return A_; }
  double max_thrust_N(int i) const { return hi_[static_cast<std::size_t>(i)]; }

  //! Rotor i (0-based) is out (issue 15, a lost rotor): from now on its thrust is fixed at 0
  //! and the others produce the wrench as far as they can, torque first: with a rotor out the
  //! least squares weighs the torque rows kTorquePriority times the force rows (a wrench the
  //! remaining rotors cannot produce then costs force, not attitude control). Returns false
  //! for a bad index.
  bool disable_rotor(int i);
  static constexpr double kTorquePriority = 3.0;
  bool rotor_disabled(int i) const { return disabled_[static_cast<std::size_t>(i)]; }
  //! With a rotor out (no effect before disable_rotor): the force component along dir_B (unit,
  //! in B; the fault-tolerant mode passes world up) also weighs `weight` times the other force
  //! axes in the least squares, so a wrench the remaining rotors cannot produce costs
  //! horizontal force before it costs the vertical force that holds the weight (issue 15).
  //! weight 1 (or a non-finite / zero dir_B) = no priority. torque_weight (> 0) replaces
  //! kTorquePriority. Throws nothing, no allocation.
  void set_force_priority(const Vec3& dir_B, double weight, double torque_weight = kTorquePriority);

 private:
  AllocationMatrix A_;
  std::array<double, kMaxRotors> hi_{};
  std::array<bool, kMaxRotors> disabled_{};
  bool any_disabled_ = false;
  AllocationMatrix A_weighted_;  // W A once a rotor is out: W = diag(force_weight_, torque_weight_ I3)
  Mat3 force_weight_ = Mat3::Identity();  // I + (weight - 1) d d^T (set_force_priority)
  double torque_weight_ = kTorquePriority;
  bool force_priority_ = false;
  AllocatorParams params_;
  int n_ = 0;
};

//! A device that produces body wrenches with its own dynamics. apply() is the hot path:
//! no allocation, no throw.
class Actuator {
 public:
  virtual ~Actuator() = default;
  //! Commands desired_B (held over the step), advances the actuator state by dt_s [s] and
  //! returns the wrench produced, averaged over the step (the exact mean of the lagged
  //! response, so the impulse delivered to the body is exact).
  virtual Wrench apply(const Wrench& desired_B, double dt_s) = 0;
  //! Sets the state as if `produced_B` had been commanded for ever (a trimmed start).
  virtual void reset(const Wrench& produced_B = {}) = 0;
  //! True if the last desired wrench could not be produced (clipped / infeasible).
  virtual bool saturated() const = 0;
  //! Rotor thrusts [N] at the end of the last step; empty for a wrench-level actuator.
  virtual std::span<const double> rotor_thrusts_N() const = 0;
  //! The wrench produced at the end of the last step.
  virtual Wrench current_wrench_B() const = 0;
  //! A lost rotor (issue 15): rotor `index` produces no thrust from now on; with `detected`
  //! the allocation knows it and redistributes. False when the actuator has no such rotor.
  virtual bool fail_rotor(int /*index*/, bool /*detected*/) { return false; }
  //! ThrustAllocator::set_force_priority for an actuator with an allocation (else nothing).
  virtual void set_force_priority(const Vec3& /*dir_B*/, double /*weight*/, double /*torque_weight*/) {}
};

//! Fixed unidirectional rotors: allocation (ThrustAllocator) of the desired wrench, then a
//! first-order lag per rotor, solved exactly over each step. The allocation reruns only
//! when the desired wrench changes.
class RotorActuator final : public Actuator {
 public:
  explicit RotorActuator(const std::vector<RotorSpec>& rotors, const AllocatorParams& params = {});

  Wrench apply(const Wrench& desired_B, double dt_s) override;
  void reset(const Wrench& produced_B = {}) override;
  bool saturated() const override { return last_.saturated; }
  std::span<const double> rotor_thrusts_N() const override;
  Wrench current_wrench_B() const override;
  //! Its thrust drops to 0 at once (a stopped motor) and stays there; detected: the allocator
  //! fixes it at 0 (ThrustAllocator::disable_rotor) and re-allocates at the next apply().
  bool fail_rotor(int index, bool detected) override;
  //! Re-allocates at the next apply() when it changes the weighting.
  void set_force_priority(const Vec3& dir_B, double weight, double torque_weight) override;
  bool rotor_failed(int index) const { return failed_[static_cast<std::size_t>(index)]; }

  //! Rotor thrust commands [N] from the last allocation (within [0, max]).
  std::span<const double> rotor_commands_N() const;
  const AllocationResult& last_allocation() const { return last_; }
  const ThrustAllocator& allocator() const { return allocator_; }

 private:
  ThrustAllocator allocator_;
  std::array<double, kMaxRotors> tau_s_{};
  std::array<double, kMaxRotors> thrust_{};
  std::array<double, kMaxRotors> command_{};
  std::array<double, kMaxRotors> mean_{};
  std::array<bool, kMaxRotors> failed_{};
  Wrench last_desired_;
  bool have_desired_ = false;
  AllocationResult last_;
};

struct BoxWrenchParams {
  Vec3 max_force_N = Vec3::Constant(45.0);   //!< |force_B| per axis <= this
  Vec3 max_torque_Nm = Vec3::Constant(2.0);  //!< |torque_B| per axis <= this
  double time_constant_s = 0.03;             //!< first-order lag on each wrench axis; 0 = none

  std::vector<std::string> validate() const;
};

//! The simple option: the desired wrench clipped per axis to symmetric bounds (no attitude
//! dependence, no allocation), then a first-order lag per axis.
class BoxWrenchActuator final : public Actuator {
 public:
  explicit BoxWrenchActuator(const BoxWrenchParams& params = {});

  Wrench apply(const Wrench& desired_B, double dt_s) override;
  void reset(const Wrench& produced_B = {}) override;
  bool saturated() const override { return saturated_; }
  std::span<const double> rotor_thrusts_N() const override { return {}; }
  Wrench current_wrench_B() const override { return Wrench::from_vector(wrench_); }

 private:
  BoxWrenchParams params_;
  Vec6 limit_;
  Vec6 wrench_ = Vec6::Zero();
  bool saturated_ = false;
};

}  // namespace omnidwa::sim
