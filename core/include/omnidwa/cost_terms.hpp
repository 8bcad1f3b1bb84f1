#pragma once
// The cost terms of the paper's objective (section II-C). Each term scores a batch of
// rollouts at once and returns its RAW value; the weights live outside the terms
// (CostWeights), so each term's weighted contribution can be reported separately.
//   J = w_goal C_goal + w_path C_path + w_head C_head + w_look C_look
//       + w_clear C_clear + w_face C_face                                 (eq. 2)
//
// A new term: its row in kCostTerms (cost_weights.hpp: CostTermId, kCostTermCount, its
// CostWeights member and defaults, name, equation, input, bound, rounding), its single-rollout
// form below and its row of exact forms in cost_terms.cpp. Every per-term array, name, the
// planner's evaluations (plain, one-pass, best-first: their loops run over kCostTerms) and
// the pruning margin follow. Only the fused kernels name terms, and static_asserts stop the
// build when a new row needs them: a term of input EndPoseUnknown needs its place in
// cost_clear_face, a term of bound EndPose or UnknownSet in cost_lower_bounds /
// UnknownCostBounds::term_lower_bound (cost_bounds.cpp); a term of input EndPose or Rollout
// and bound None needs neither.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "omnidwa/cost_weights.hpp"
#include "omnidwa/global_path.hpp"
#include "omnidwa/obstacle_map.hpp"
#include "omnidwa/path_distance.hpp"
#include "omnidwa/rollout.hpp"

namespace omnidwa {

//! O_u as coordinate arrays (PlannerConfig::unknown_linear_scan): eqs. 7 and 8 over a set of
//! more than kSmallUnknownSet points scan these arrays in point order instead of asking the
//! KD-tree (see cost_clear(p_S, ctx)). assign() allocates only when the set grows.
struct UnknownPointArrays {
  std::vector<double> x, y, z;
  std::size_t n = 0;
  void assign(const std::vector<Vec3>& points);
};

//! O_u sets up to this size are scanned linearly by eqs. 7 and 8 whatever the context (point
//! order, one running sum): the result depends only on the set.
inline constexpr std::size_t kSmallUnknownSet = 256;

//! Everything the terms need besides the rollouts, fixed for one planning cycle.
struct CostContext {
  Vec3 p_goal_W = Vec3::Zero();      //!< local goal position
  Quat q_goal_W = Quat::Identity();  //!< local goal orientation
  Vec3 p_look_W = Vec3::Zero();      //!< look-ahead point
  const GlobalPath* path = nullptr;
  std::size_t path_segment_first = 0;  //!< local window of segments [first, last)
  std::size_t path_segment_last = 0;
  //! Optional accelerator for C_path over the same window (same values bit for bit).
  const PathDistanceGrid* path_grid = nullptr;
  //! Optional accelerator for a few rollouts (same values bit for bit), used when no grid is set.
  const PathSegmentBlocks* path_blocks = nullptr;
  Vec3 camera_axis_B = Vec3::UnitX();  //!< optical axis in the body frame
  const DistanceQuery* unknown = nullptr;  //!< O_u (may be null or empty)
  double field_radius_m = 2.0;            //!< r_field of eq. 7
  double clearance_min_distance_m = 0.05; //!< eq. 7 guard: d is taken as max(d, this)
  //! The points of `unknown` as arrays, or null (PlannerConfig::unknown_linear_scan). When set
  //! and the set has more than kSmallUnknownSet points, C_clear is summed in point order in 4
  //! interleaved partial sums (point k into sum k mod 4, then (s0 + s1) + (s2 + s3)) and
  //! C_face takes the lowest-index nearest point, by a vectorised scan; null: the KD-tree's
  //! radius search and nearest query (its traversal order). The two differ in the last bits of
  //! C_clear only; every evaluation of one cycle uses the same.
  const UnknownPointArrays* unknown_arrays = nullptr;
};

class CostTerm {
 public:
  virtual ~CostTerm() = default;
  virtual CostTermId id() const = 0;
  //! out[i] = raw cost of rollout i, for every i in `indices`. Thread-safe (const), no
  //! allocation; `out` is indexed by rollout index.
  virtual void score(const CostContext& ctx, const RolloutBatch& rollouts,
                     std::span<const std::uint32_t> indices, std::span<double> out) const = 0;
};

//! The terms of kCostTerms, in CostTermId order.
std::vector<std::unique_ptr<CostTerm>> make_cost_terms();

//! The exact form of term `id` for rollout i of r (its end pose is slot K-1): bit for bit
//! what make_cost_terms()'s term `id` writes for i. The forms are declared once, in
//! cost_terms.cpp, beside kCostTerms' order.
double cost_term(CostTermId id, const CostContext& ctx, const RolloutBatch& r, std::size_t i);

// Single-rollout forms (the same formulas; used by the terms and by tests).
double cost_goal(const Vec3& p_S, const Vec3& p_goal);                                  // eq. 3
double cost_path(const RolloutBatch& r, std::size_t i, const GlobalPath& path,
                 std::size_t seg_first, std::size_t seg_last);                          // eq. 4
//! eq. 4 through the grid: the same value as cost_path over the grid's window, bit for bit.
double cost_path(const RolloutBatch& r, std::size_t i, const PathDistanceGrid& grid);
double cost_head(const Quat& q_S, const Quat& q_goal);                                  // eq. 5
double cost_look(const Vec3& p_S, const Quat& q_S, const Vec3& camera_axis_B, const Vec3& p_look); // eq. 6
double cost_clear(const Vec3& p_S, const DistanceQuery* unknown, double r_field, double d_min);     // eq. 7
double cost_face(const Vec3& p_S, const Quat& q_S, const Vec3& camera_axis_B, const DistanceQuery* unknown); // eq. 8
//! eq. 4 as the Path term computes it from the context (grid if any, else the segment blocks
//! if any, else the window loop).
double cost_path(const CostContext& ctx, const RolloutBatch& r, std::size_t i);
//! eqs. 7 and 8 as the Clear and Face terms compute them from the context (ctx.unknown,
//! through ctx.unknown_arrays when set, see there).
double cost_clear(const Vec3& p_S, const CostContext& ctx);
double cost_face(const Vec3& p_S, const Quat& q_S, const CostContext& ctx);
//! eqs. 7 and 8 in one pass: *clear and *face are bit for bit cost_clear(p_S, ctx) and
//! cost_face(p_S, q_S, ctx).
void cost_clear_face(const Vec3& p_S, const Quat& q_S, const CostContext& ctx, double* clear, double* face);

}  // namespace omnidwa
