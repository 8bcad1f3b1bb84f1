#pragma once
// Rollouts (paper section II-A/II-B): each sampled body twist held constant over the
// horizon H, evaluated in closed form (geometry.hpp) at K evenly spaced times
// t_k = (k + 1) H / K, k = 0..K-1 (t = 0 is the current pose and is not stored; the last
// pose is the end pose p_S, q_S of the cost terms). Struct-of-arrays storage.
#include <cstddef>
#include <vector>

#include "omnidwa/geometry.hpp"

namespace omnidwa {

//! N twists, struct-of-arrays (one array per axis vx, vy, vz, wx, wy, wz).
struct TwistBatch {
  std::vector<double> v[6];
  std::size_t size() const { return v[0].size(); }
  //! Resizes every axis; allocates only when growing past the capacity.
  void resize(std::size_t n) {
    for (auto& a : v) a.resize(n);
  }
  Twist get(std::size_t i) const {
    return {Vec3(v[0][i], v[1][i], v[2][i]), Vec3(v[3][i], v[4][i], v[5][i])};
  }
  void set(std::size_t i, const Twist& t) {
    const auto a = t.to_array();
    for (int d = 0; d < 6; ++d) v[d][i] = a[d];
  }
};

//! N rollouts of K poses each: index [i * K + k]. Positions and unit quaternions.
struct RolloutBatch {
  std::size_t count = 0;
  std::size_t poses_per_rollout = 0;
  double horizon_s = 0.0;
  std::vector<double> px, py, pz, qw, qx, qy, qz;

  //! Allocates only when n * K exceeds the capacity reached so far.
  void resize(std::size_t n, std::size_t k);
  std::size_t index(std::size_t i, std::size_t k) const { return i * poses_per_rollout + k; }
  Vec3 position(std::size_t i, std::size_t k) const {
    const std::size_t j = index(i, k);
    return {px[j], py[j], pz[j]};
  }
  Quat orientation(std::size_t i, std::size_t k) const {
    const std::size_t j = index(i, k);
    return Quat(qw[j], qx[j], qy[j], qz[j]);
  }
  Pose pose(std::size_t i, std::size_t k) const { return {position(i, k), orientation(i, k)}; }
  void set_pose(std::size_t i, std::size_t k, const Pose& T);
  Pose end_pose(std::size_t i) const { return pose(i, poses_per_rollout - 1); }
  //! Time of pose k [s].
  double time(std::size_t k) const {
    return horizon_s * static_cast<double>(k + 1) / static_cast<double>(poses_per_rollout);
  }
};

//! End poses T_W_B0 exp(H xi_i) of twists[first, last), struct of arrays, indexed by sample.
struct EndPoses {
  std::vector<double> px, py, pz, qw, qx, qy, qz;
  void resize(std::size_t n) {
    for (auto* a : {&px, &py, &pz, &qw, &qx, &qy, &qz}) a->resize(n);
  }
};

//! The planner's end poses: the closed form of integrate_twist (geometry.hpp), evaluated in
//! blocks of samples with loops the compiler vectorises, and with this file's own sine and
//! cosine (Cody-Waite reduction by pi/2, Taylor polynomials on [-pi/4, pi/4], within 2 ulp of
//! the correctly rounded values; arguments beyond 1e5 rad go to std::sin/std::cos). Agrees
//! with integrate_twist to ~1e-15 (not bit for bit: a different sine and order of operations);
//! every planner path (faithful and fast) uses this one function, so their end poses are the
//! same doubles. Writes `out` at [first, last) (sized by the caller) and, if `rollouts` is not
//! null, the same values into its slot K-1. No allocation.
void compute_end_poses(const Pose& T_W_B0, const TwistBatch& twists, double horizon_s, std::size_t first,
                       std::size_t last, EndPoses* out, RolloutBatch* rollouts);

//! Fills rollouts[first, last) from twists[first, last): poses k < K-1 compose the exact
//! exponential of each twist over dt = H/K from T_W_B0 (exp(k dt xi) = exp(dt xi)^k, so this
//! is the closed form up to rounding); the end pose K-1 is the closed form itself,
//! compute_end_poses, the same double values the planner's cost terms see when it computes end
//! poses first (compute_rollout). rollouts must be resized first. No allocation.
void compute_rollouts(const Pose& T_W_B0, const TwistBatch& twists, double horizon_s,
                      RolloutBatch& rollouts, std::size_t first, std::size_t last);

//! One rollout i of twist xi whose end pose end_W (compute_end_poses) is already
//! known: the same poses as compute_rollouts. rollouts.horizon_s must already be H.
void compute_rollout(const Pose& T_W_B0, const Twist& xi, const Pose& end_W, double horizon_s,
                     RolloutBatch& rollouts, std::size_t i);

}  // namespace omnidwa
