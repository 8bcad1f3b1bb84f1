#include "omnidwa/sim/actuators.hpp"
#include "omnidwa/sim/omnicopter.hpp"
#include "omnidwa/validation.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include "omnidwa/vehicle.hpp"

namespace omnidwa::sim {
namespace {


std::string vec(const Vec3& v) { return format_vec(v); }

const char* const kWrenchAxis[6] = {"fx", "fy", "fz", "tx", "ty", "tz"};

constexpr int kMaxRows = 6 + kMaxRotors;
using SubMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRows, kMaxRotors>;
using SubVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1>;
using RotorVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRotors, 1>;

// Working-set flag per rotor: free, or fixed at its lower / upper bound.
enum Bound : std::int8_t { kFree = 0, kLower = -1, kUpper = 1 };

// Mean over [0, h] and end value of x' = (c - x) / tau from x0: the exact first-order lag.
struct LagStep {
  double end, mean;
};
LagStep lag_step(double x0, double c, double tau, double h) {
  if (tau <= 0.0) return {c, c};
  const double e = std::exp(-h / tau);
  return {c + (x0 - c) * e, c + (x0 - c) * (tau / h) * (1.0 - e)};
}

}  // namespace

std::vector<std::string> RotorSpec::validate() const {
  std::vector<std::string> p;
  if (!all_finite(position_B)) p.push_back("position_B must be finite, got " + vec(position_B));
  if (!all_finite(thrust_dir_B) || std::abs(thrust_dir_B.norm() - 1.0) > 1e-9)
    p.push_back("thrust_dir_B must be a unit vector, got " + vec(thrust_dir_B) + " (norm " +
                format_number(thrust_dir_B.norm()) + ")");
  if (!std::isfinite(max_thrust_N) || max_thrust_N <= 0.0)
    p.push_back("max_thrust_N must be finite and > 0, got " + format_number(max_thrust_N));
  if (!std::isfinite(time_constant_s) || time_constant_s < 0.0)
    p.push_back("time_constant_s must be finite and >= 0, got " + format_number(time_constant_s));
  if (!std::isfinite(torque_coeff_m))
    p.push_back("torque_coeff_m must be finite, got " + format_number(torque_coeff_m));
  return p;
}

std::vector<RotorSpec> omnicopter_rotors() {
  // The shared definition (omnicopter.hpp); rotor centres = the planner's rotor spheres.
  std::vector<RotorSpec> rotors(omnicopter::kRotorCount);
  for (int k = 0; k < omnicopter::kRotorCount; ++k) {
    RotorSpec& r = rotors[static_cast<std::size_t>(k)];
    r.position_B = omnicopter::rotor_position_B(k);
    r.thrust_dir_B = omnicopter::rotor_thrust_dir_B(k);
    r.max_thrust_N = omnicopter::kRotorMaxThrust_N;
    r.time_constant_s = omnicopter::kRotorTimeConstant_s;
    r.torque_coeff_m = omnicopter::rotor_torque_coeff_m(k);
  }
  return rotors;
}

AllocationMatrix allocation_matrix(const std::vector<RotorSpec>& rotors) {
  AllocationMatrix A(6, static_cast<Eigen::Index>(rotors.size()));
  for (std::size_t i = 0; i < rotors.size(); ++i) {
    const RotorSpec& r = rotors[i];
    const auto c = static_cast<Eigen::Index>(i);
    A.block<3, 1>(0, c) = r.thrust_dir_B;
    A.block<3, 1>(3, c) = r.position_B.cross(r.thrust_dir_B) + r.torque_coeff_m * r.thrust_dir_B;
  }
  return A;
}

std::vector<std::string> validate_rotors(const std::vector<RotorSpec>& rotors) {
  std::vector<std::string> p;
  if (rotors.empty() || rotors.size() > static_cast<std::size_t>(kMaxRotors)) {
    p.push_back("rotors: count must be in [1, " + std::to_string(kMaxRotors) + "], got " +
                std::to_string(rotors.size()));
    return p;
  }
  for (std::size_t i = 0; i < rotors.size(); ++i)
    for (auto& e : rotors[i].validate()) p.push_back("rotors[" + std::to_string(i) + "]." + e);
  if (!p.empty()) return p;

  const AllocationMatrix A = allocation_matrix(rotors);
  Eigen::JacobiSVD<Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxRotors>> svd(A);
  const auto& sv = svd.singularValues();
  int rank = 0;
  for (Eigen::Index i = 0; i < sv.size(); ++i)
    if (sv(i) > 1e-9 * sv(0)) ++rank;
  if (rank < 6) {
    p.push_back("rotors: allocation matrix must have rank 6 (full actuation), got rank " +
                std::to_string(rank));
    return p;
  }
  // Positive span: every +-e_i wrench must be reachable with thrusts >= 0. Checked with a
  // wrench small enough that the thrust upper bounds never bind.
  double fmin = rotors[0].max_thrust_N;
  for (const auto& r : rotors) fmin = std::min(fmin, r.max_thrust_N);
  const double delta = 1e-3 * fmin * sv(sv.size() - 1);
  std::vector<RotorSpec> unbounded = rotors;
  for (auto& r : unbounded) r.max_thrust_N = 1e6 * fmin;
  AllocatorParams ap;
  const ThrustAllocator alloc(unbounded, ap);
  std::array<double, kMaxRotors> f{};
  const std::span<double> fs(f.data(), rotors.size());
  for (int axis = 0; axis < 6; ++axis) {
    for (double sign : {1.0, -1.0}) {
      Vec6 w = Vec6::Zero();
      w(axis) = sign * delta;
      alloc.allocate(Wrench::from_vector(w), fs);
      const double res = (alloc.wrench(fs).to_vector() - w).norm();
      if (res > 1e-6 * delta)
        p.push_back(std::string("rotors: thrust directions do not positively span the wrench space: ") +
                    (sign > 0 ? "+" : "-") + kWrenchAxis[axis] + " is unreachable with thrust >= 0");
    }
  }
  return p;
}

std::vector<std::string> AllocatorParams::validate() const {
  std::vector<std::string> p;
  if (!std::isfinite(thrust_regularization) || thrust_regularization <= 0.0 ||
      thrust_regularization > 1e-3)
    p.push_back("allocator.thrust_regularization must be in (0, 1e-3], got " +
                format_number(thrust_regularization));
  if (!std::isfinite(saturation_tolerance) || saturation_tolerance <= 0.0)
    p.push_back("allocator.saturation_tolerance must be finite and > 0, got " +
                format_number(saturation_tolerance));
  if (max_iterations < 1)
    p.push_back("allocator.max_iterations must be >= 1, got " + std::to_string(max_iterations));
  return p;
}

ThrustAllocator::ThrustAllocator(const std::vector<RotorSpec>& rotors, const AllocatorParams& params)
    : params_(params) {
  std::vector<std::string> p;
  if (rotors.empty() || rotors.size() > static_cast<std::size_t>(kMaxRotors))
    p.push_back("rotors: count must be in [1, " + std::to_string(kMaxRotors) + "], got " +
                std::to_string(rotors.size()));
  else
    for (std::size_t i = 0; i < rotors.size(); ++i)
      for (auto& e : rotors[i].validate()) p.push_back("rotors[" + std::to_string(i) + "]." + e);
  for (auto& e : params.validate()) p.push_back(std::move(e));
  throw_if_invalid(p, "ThrustAllocator");
  n_ = static_cast<int>(rotors.size());
  A_ = allocation_matrix(rotors);
  for (int i = 0; i < n_; ++i) hi_[static_cast<std::size_t>(i)] = rotors[static_cast<std::size_t>(i)].max_thrust_N;
}

bool ThrustAllocator::disable_rotor(int i) {
  if (i < 0 || i >= n_) return false;
  disabled_[static_cast<std::size_t>(i)] = true;
  any_disabled_ = true;
  A_weighted_ = A_;
  if (force_priority_) A_weighted_.topRows<3>() = force_weight_ * A_.topRows<3>();
  A_weighted_.bottomRows<3>() *= torque_weight_;
  return true;
}

void ThrustAllocator::set_force_priority(const Vec3& dir_B, double weight, double torque_weight) {
  const double n = dir_B.norm();
  const bool on = std::isfinite(weight) && weight > 0.0 && weight != 1.0 && std::isfinite(n) && n > 1e-9;
  const double tw = std::isfinite(torque_weight) && torque_weight > 0.0 ? torque_weight : kTorquePriority;
  if (!on && !force_priority_ && tw == torque_weight_) return;
  if (tw != torque_weight_ && any_disabled_) A_weighted_.bottomRows<3>() = tw * A_.bottomRows<3>();
  torque_weight_ = tw;
  force_priority_ = on;
  if (on) {
    const Vec3 d = dir_B / n;
    force_weight_ = Mat3::Identity() + (weight - 1.0) * d * d.transpose();
  } else {
    force_weight_.setIdentity();
  }
  if (!any_disabled_) return;
  if (force_priority_) A_weighted_.topRows<3>() = force_weight_ * A_.topRows<3>();
  else A_weighted_.topRows<3>() = A_.topRows<3>();
}

Wrench ThrustAllocator::wrench(std::span<const double> thrusts_N) const {
  Vec6 w = Vec6::Zero();
  for (int i = 0; i < n_; ++i) w += A_.col(i) * thrusts_N[static_cast<std::size_t>(i)];
  return Wrench::from_vector(w);
}

AllocationResult ThrustAllocator::allocate(const Wrench& desired_B, std::span<double> thrusts_N) const {
  AllocationResult res;
  const Vec6 w_desired = desired_B.to_vector();
  // A rotor out: torque first (disable_rotor); else the plain least squares.
  const AllocationMatrix& A_ = any_disabled_ ? A_weighted_ : this->A_;
  Vec6 w = w_desired;
  if (any_disabled_) {
    if (force_priority_) w.head<3>() = force_weight_ * w_desired.head<3>();
    w.tail<3>() *= torque_weight_;
  }
  const int n = n_;
  if (!w.allFinite()) {
    for (int i = 0; i < n; ++i) thrusts_N[static_cast<std::size_t>(i)] = 0.0;
    res.residual_norm = std::numeric_limits<double>::infinity();
    res.saturated = true;
    res.converged = false;
    return res;
  }
  const double sqrt_eps = std::sqrt(params_.thrust_regularization);
  std::array<Bound, kMaxRotors> ws{};
  std::array<int, kMaxRotors> idx{};
  RotorVector x = RotorVector::Zero(n);
  RotorVector p(n);
  SubMatrix M;
  SubVector rhs;

  // Minimiser over the free rotors with the fixed ones held at x: the augmented least
  // squares [A_F; sqrt(eps) I] x_F = [w - A_W x_W; 0] by Householder QR (no normal equations).
  auto solve_free = [&]() {
    Vec6 r = w;
    int nf = 0;
    for (int i = 0; i < n; ++i) {
      if (ws[static_cast<std::size_t>(i)] == kFree) idx[static_cast<std::size_t>(nf++)] = i;
      else r -= A_.col(i) * x(i);
    }
    p = x;
    if (nf == 0) return;
    M.setZero(6 + nf, nf);
    rhs.setZero(6 + nf);
    for (int k = 0; k < nf; ++k) {
      M.block(0, k, 6, 1) = A_.col(idx[static_cast<std::size_t>(k)]);
      M(6 + k, k) = sqrt_eps;
    }
    rhs.head<6>() = r;
    const Eigen::HouseholderQR<SubMatrix> qr(M);
    const SubVector sol = qr.solve(rhs);
    for (int k = 0; k < nf; ++k) p(idx[static_cast<std::size_t>(k)]) = sol(k);
  };

  // Start: the unconstrained minimiser clipped into the box; clipped rotors enter the
  // working set at the bound they were clipped to.
  // A disabled rotor is fixed at 0 and never released (it is not a variable).
  for (int i = 0; i < n; ++i)
    if (disabled_[static_cast<std::size_t>(i)]) ws[static_cast<std::size_t>(i)] = kLower;
  solve_free();
  for (int i = 0; i < n; ++i) {
    const double hi = hi_[static_cast<std::size_t>(i)];
    if (disabled_[static_cast<std::size_t>(i)]) continue;
    if (p(i) <= 0.0) x(i) = 0.0, ws[static_cast<std::size_t>(i)] = kLower;
    else if (p(i) >= hi) x(i) = hi, ws[static_cast<std::size_t>(i)] = kUpper;
    else x(i) = p(i);
  }

  const double grad_tol = 1e-12 * (1.0 + w.norm());
  bool converged = false;
  int it = 0;
  for (; it < params_.max_iterations; ++it) {
    solve_free();
    // Longest feasible step from x toward p; the first bound hit blocks.
    double alpha = 1.0;
    int block = -1;
    Bound block_bound = kFree;
    for (int i = 0; i < n; ++i) {
      if (ws[static_cast<std::size_t>(i)] != kFree) continue;
      const double hi = hi_[static_cast<std::size_t>(i)];
      const double d = p(i) - x(i);
      if (p(i) < 0.0 && d < 0.0) {
        const double a = (0.0 - x(i)) / d;
        if (a < alpha) alpha = a, block = i, block_bound = kLower;
      } else if (p(i) > hi && d > 0.0) {
        const double a = (hi - x(i)) / d;
        if (a < alpha) alpha = a, block = i, block_bound = kUpper;
      }
    }
    if (block >= 0) {
      alpha = std::clamp(alpha, 0.0, 1.0);
      for (int i = 0; i < n; ++i)
        if (ws[static_cast<std::size_t>(i)] == kFree) x(i) += alpha * (p(i) - x(i));
      x(block) = block_bound == kLower ? 0.0 : hi_[static_cast<std::size_t>(block)];
      ws[static_cast<std::size_t>(block)] = block_bound;
      continue;
    }
    for (int i = 0; i < n; ++i)
      if (ws[static_cast<std::size_t>(i)] == kFree)
        x(i) = std::clamp(p(i), 0.0, hi_[static_cast<std::size_t>(i)]);
    // KKT: gradient g = A^T (A x - w) + eps x; a rotor at its lower bound may stay there only
    // if g_i >= 0, at its upper bound only if g_i <= 0. Release the worst violator.
    const Vec6 r = A_ * x - w;
    int release = -1;
    double worst = -grad_tol;
    for (int i = 0; i < n; ++i) {
      const Bound b = ws[static_cast<std::size_t>(i)];
      if (b == kFree || disabled_[static_cast<std::size_t>(i)]) continue;
      const double g = A_.col(i).dot(r) + params_.thrust_regularization * x(i);
      const double lambda = b == kLower ? g : -g;
      if (lambda < worst) worst = lambda, release = i;
    }
    if (release < 0) {
      converged = true;
      ++it;
      break;
    }
    ws[static_cast<std::size_t>(release)] = kFree;
  }

  for (int i = 0; i < n; ++i) thrusts_N[static_cast<std::size_t>(i)] = x(i);
  res.residual_norm = (this->A_ * x - w_desired).norm();
  res.saturated = res.residual_norm > params_.saturation_tolerance * (1.0 + w_desired.norm());
  res.converged = converged;
  res.iterations = it;
  return res;
}

RotorActuator::RotorActuator(const std::vector<RotorSpec>& rotors, const AllocatorParams& params)
    : allocator_(rotors, params) {
  for (std::size_t i = 0; i < rotors.size(); ++i) tau_s_[i] = rotors[i].time_constant_s;
}

std::span<const double> RotorActuator::rotor_thrusts_N() const {
  return {thrust_.data(), static_cast<std::size_t>(allocator_.rotor_count())};
}

std::span<const double> RotorActuator::rotor_commands_N() const {
  return {command_.data(), static_cast<std::size_t>(allocator_.rotor_count())};
}

Wrench RotorActuator::current_wrench_B() const { return allocator_.wrench(rotor_thrusts_N()); }

void RotorActuator::reset(const Wrench& produced_B) {
  const std::size_t n = static_cast<std::size_t>(allocator_.rotor_count());
  last_ = allocator_.allocate(produced_B, {command_.data(), n});
  for (std::size_t i = 0; i < n; ++i) thrust_[i] = mean_[i] = failed_[i] ? 0.0 : command_[i];
  last_desired_ = produced_B;
  have_desired_ = true;
}

bool RotorActuator::fail_rotor(int index, bool detected) {
  if (index < 0 || index >= allocator_.rotor_count()) return false;
  const auto i = static_cast<std::size_t>(index);
  failed_[i] = true;
  thrust_[i] = mean_[i] = 0.0;
  if (detected) {
    allocator_.disable_rotor(index);
    have_desired_ = false;  // re-allocate at the next apply()
  }
  return true;
}

void RotorActuator::set_force_priority(const Vec3& dir_B, double weight, double torque_weight) {
  allocator_.set_force_priority(dir_B, weight, torque_weight);
  have_desired_ = false;  // re-allocate at the next apply()
}

Wrench RotorActuator::apply(const Wrench& desired_B, double dt_s) {
  const std::size_t n = static_cast<std::size_t>(allocator_.rotor_count());
  if (!have_desired_ || desired_B.force_B != last_desired_.force_B ||
      desired_B.torque_B != last_desired_.torque_B) {
    last_ = allocator_.allocate(desired_B, {command_.data(), n});
    last_desired_ = desired_B;
    have_desired_ = true;
  }
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return current_wrench_B();
  for (std::size_t i = 0; i < n; ++i) {
    if (failed_[i]) continue;  // stays at 0
    const LagStep s = lag_step(thrust_[i], command_[i], tau_s_[i], dt_s);
    thrust_[i] = s.end;
    mean_[i] = s.mean;
  }
  return allocator_.wrench({mean_.data(), n});
}

std::vector<std::string> BoxWrenchParams::validate() const {
  std::vector<std::string> p;
  if (!all_finite(max_force_N) || max_force_N.minCoeff() <= 0.0)
    p.push_back("box.max_force_N must be finite and > 0 per axis, got " + vec(max_force_N));
  if (!all_finite(max_torque_Nm) || max_torque_Nm.minCoeff() <= 0.0)
    p.push_back("box.max_torque_Nm must be finite and > 0 per axis, got " + vec(max_torque_Nm));
  if (!std::isfinite(time_constant_s) || time_constant_s < 0.0)
    p.push_back("box.time_constant_s must be finite and >= 0, got " + format_number(time_constant_s));
  return p;
}

BoxWrenchActuator::BoxWrenchActuator(const BoxWrenchParams& params) : params_(params) {
  throw_if_invalid(params_.validate(), "BoxWrenchParams");
  limit_ << params_.max_force_N, params_.max_torque_Nm;
}

void BoxWrenchActuator::reset(const Wrench& produced_B) {
  const Vec6 w = produced_B.to_vector();
  wrench_ = w.allFinite() ? Vec6(w.cwiseMax(-limit_).cwiseMin(limit_)) : Vec6::Zero();
  saturated_ = !w.allFinite() || wrench_ != w;
}

Wrench BoxWrenchActuator::apply(const Wrench& desired_B, double dt_s) {
  const Vec6 w = desired_B.to_vector();
  const Vec6 c = w.allFinite() ? Vec6(w.cwiseMax(-limit_).cwiseMin(limit_)) : Vec6::Zero();
  saturated_ = !w.allFinite() || c != w;
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return current_wrench_B();
  Vec6 mean;
  for (int i = 0; i < 6; ++i) {
    const LagStep s = lag_step(wrench_(i), c(i), params_.time_constant_s, dt_s);
    wrench_(i) = s.end;
    mean(i) = s.mean;
  }
  return Wrench::from_vector(mean);
}

}  // namespace omnidwa::sim
