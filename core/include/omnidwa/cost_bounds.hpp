#pragma once
// Lower bounds of the cost terms that are cheap to evaluate for every sample (beyond the
// paper; used by the planner's best-first evaluation, PlannerConfig::best_first). Each bound
// is <= the exact term of cost_terms.hpp for the same end pose, including rounding, so a
// sample whose bounded J already exceeds a feasible J cannot be the minimum of eq. 2.
#include <array>
#include <cstddef>
#include <vector>

#include "omnidwa/cost_weights.hpp"
#include "omnidwa/geometry.hpp"
#include "omnidwa/rollout.hpp"

namespace omnidwa {

//! eq. 5: 2 sqrt(2 (1 - u)) (1 - 1e-9) <= 2 acos(u) for the same clamped u = |q_S . q_goal|
//! (u = cos t: sqrt(2 (1 - cos t)) = 2 sin(t / 2) <= t). No acos; tight for small angles.
double cost_head_lower_bound(const Quat& q_S, const Quat& q_goal);

//! Bounds of eqs. 7 and 8 over a fixed O_u, built once per cycle.
//!
//! eq. 7: O_u is split (median cuts along the widest axis) into at most kMaxGroups groups g of
//! m_g points with centroid c_g, mean squared spread s2_g = mean |o - c_g|^2 and radius r_g.
//! For a group wholly inside r_field (|p - c_g| + r_g < r_field), with a = d_min^2:
//!   sum_g 1/max(|p - o|^2, a) >= sum_g 1/(|p - o|^2 + a) >= m_g^2 / sum_g (|p - o|^2 + a)
//!                            = m_g / (|p - c_g|^2 + s2_g + a)
//! (max(x, a) <= x + a; then the harmonic-arithmetic mean inequality; then
//! sum |p - o|^2 = m |p - c|^2 + sum |o - c|^2 for the centroid c). A group not wholly inside
//! contributes 0. The sum over groups is scaled by (1 - 1e-9) for rounding.
//!
//! eq. 8: every O_u point, the nearest included, lies in the enclosing ball (centre c, radius
//! r) of O_u, so the direction v from p_S to it is within beta = asin(r / |c - p_S|) of the
//! direction to c; with alpha the angle between n_fwd and c - p_S,
//!   C_face = 1 - cos(angle(n_fwd, v)) >= 1 - cos(max(0, alpha - beta)), minus 1e-9.
class UnknownCostBounds {
 public:
  static constexpr std::size_t kMaxGroups = 8;        //!< the default group count
  static constexpr std::size_t kMaxGroupsLimit = 64;  //!< the most groups build() accepts
  //! Builds the groups (at most max_groups in [1, kMaxGroupsLimit]; more groups: a tighter
  //! C_clear bound at a proportional cost) and ball of `points` (may be empty: both bounds are
  //! then 0, as are the exact terms). Allocates only when the point count grows.
  //! second_order: clear_lower_bound() (and term_lower_bound(), not the batched form) adds
  //! each group's second-order term (below).
  void build(const std::vector<Vec3>& points, double field_radius_m, double clearance_min_distance_m,
             std::size_t max_groups = kMaxGroups, bool second_order = false);
  //! <= cost_clear(p_S, O_u, r_field, d_min).
  //! Second order (build's second_order): with y_o = |p - o|^2 + a over a group (mean mu, which
  //! is the first-order denominator, variance V, largest value y_hi <= (|p - c| + r_g)^2 + a),
  //! Taylor's theorem with the Lagrange remainder gives 1/y >= 1/mu - (y - mu)/mu^2 + (y - mu)^2
  //! / y_hi^3 (1/xi^3 >= 1/y_hi^3 for xi between y and mu), so the group's sum is >= m / mu +
  //! m V / y_hi^3. V = 4 u^T C u - 4 u . t + v for u = p - c, from the group's central moments
  //! C = E[d d^T], t = E[d (|d|^2 - s2)], v = Var(|d|^2) (d = o - c), lowered by 1e-9 of its
  //! terms' magnitudes for rounding.
  double clear_lower_bound(const Vec3& p_S) const;
  //! <= cost_face(p_S, q_S, camera axis, O_u) + 1e-15, with n_fwd = q_S * camera axis (unit):
  //! the bound is >= 0, and cost_face rounds to -4.4e-16 when n_fwd points at o_min (the
  //! planner's pruning margin has w_face * 1e-15 for that).
  double face_lower_bound(const Vec3& p_S, const Vec3& n_fwd) const;
  std::size_t group_count() const { return count_; }
  //! L[j] += weight * clear_lower_bound(p_j) (up to rounding, covered by the factor) for the
  //! m positions (px, py, pz)[j]; a loop over groups outside, samples inside (vectorised).
  void add_clear_lower_bounds(const double* px, const double* py, const double* pz, std::size_t m, double weight,
                              double* L) const;
  //! L[j] += weight * face_lower_bound(p_j, n_j), vectorised.
  void add_face_lower_bounds(const double* px, const double* py, const double* pz, const double* nx, const double* ny,
                             const double* nz, std::size_t m, double weight, double* L) const;
  //! The bound of term `id` (a term whose kCostTerms bound is UnknownSet): clear_lower_bound or
  //! face_lower_bound at the end pose (p_S, q_S); 0 for any other term.
  double term_lower_bound(CostTermId id, const Vec3& p_S, const Quat& q_S, const Vec3& camera_axis_B) const;

 private:
  struct Group {
    Vec3 c;
    double m, s2_plus_a, inside2;  //!< inside2: |p - c|^2 below this means wholly inside r_field
    double r = 0.0;                //!< radius, rounded up (second order)
    double cxx = 0, cyy = 0, czz = 0, cxy = 0, cxz = 0, cyz = 0, tx = 0, ty = 0, tz = 0, v = 0, trace = 0;
  };
  bool second_order_ = false;
  double a_ = 0.0;
  Group groups_[kMaxGroupsLimit];
  std::size_t count_ = 0;
  Vec3 ball_c_ = Vec3::Zero();
  double ball_r_ = 0.0;
  bool empty_ = true;
  std::vector<std::size_t> order_;
};

//! What the batched lower bound of J needs: eq. 2's weights and the terms' targets.
struct LowerBoundContext {
  std::array<double, kCostTermCount> w{};  //!< weights in CostTermId order (kCostTerms)
  Vec3 p_goal_W = Vec3::Zero(), p_look_W = Vec3::Zero(), camera_axis_B = Vec3::UnitX();
  Quat q_goal_W = Quat::Identity();
  const UnknownCostBounds* unknown = nullptr;  //!< null: the C_clear and C_face bounds are 0
};

//! L[i] for i in [first, last): a lower bound of J_i - w_path C_path,i (so of J_i) from the end
//! poses alone, summed w_goal, w_head, w_look, w_clear, w_face (the terms whose kCostTerms
//! bound is EndPose or UnknownSet, fused in one vectorised kernel; a term of bound None adds 0): C_goal and C_look as computed
//! here (another order of operations than cost_terms.cpp, so scaled by 1 - 1e-12 and lowered
//! by 1e-12, which covers the difference), cost_head_lower_bound, the O_u bounds. Loops over
//! samples, vectorised; no allocation. L is indexed by sample, like `ends`.
void cost_lower_bounds(const LowerBoundContext& ctx, const EndPoses& ends, std::size_t first, std::size_t last,
                       double* L);

}  // namespace omnidwa
