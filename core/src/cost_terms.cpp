#include "omnidwa/cost_terms.hpp"

#include "omnidwa/path_distance.hpp"

#include "simd_clones.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace omnidwa {

void UnknownPointArrays::assign(const std::vector<Vec3>& points) {
  n = points.size();
  // Padded to a multiple of 4 with far-away points (beyond any r_field: they add +0.0).
  const std::size_t padded = (n + 3) / 4 * 4;
  x.resize(padded), y.resize(padded), z.resize(padded);
  for (std::size_t k = 0; k < n; ++k) x[k] = points[k].x(), y[k] = points[k].y(), z[k] = points[k].z();
  for (std::size_t k = n; k < padded; ++k) x[k] = y[k] = z[k] = 1e30;
}

namespace {

// The linear scan of eqs. 7 and 8 over the arrays (CostContext::unknown_arrays): 4 interleaved
// partial sums of C_clear (point k into lane k mod 4; a point at or beyond r_field adds +0.0,
// which leaves a sum unchanged), combined as (s0 + s1) + (s2 + s3); the nearest point's squared
// distance and lowest index per lane, then over the lanes. Vectorised (4 lanes per step).
OMNIDWA_SIMD_CLONES void scan_unknown(const UnknownPointArrays& a, const Vec3& p_S, double rf2, double dmin2,
                                      double* clear, double* nearest2, std::size_t* nearest_idx) {
  const double px = p_S.x(), py = p_S.y(), pz = p_S.z();
  const double* __restrict ax = a.x.data();
  const double* __restrict ay = a.y.data();
  const double* __restrict az = a.z.data();
  double s[4] = {0.0, 0.0, 0.0, 0.0};
  double best[4] = {INFINITY, INFINITY, INFINITY, INFINITY};
  std::size_t bi[4] = {0, 0, 0, 0};
  const std::size_t padded = a.x.size();
  for (std::size_t k = 0; k < padded; k += 4)
    for (std::size_t l = 0; l < 4; ++l) {
      const double dx = px - ax[k + l], dy = py - ay[k + l], dz = pz - az[k + l];
      const double d2 = dx * dx + dy * dy + dz * dz;  // squared_distance(p_S, o)
      s[l] += d2 < rf2 ? 1.0 / std::max(d2, dmin2) : 0.0;
      const bool closer = d2 < best[l];
      best[l] = closer ? d2 : best[l];
      bi[l] = closer ? k + l : bi[l];
    }
  *clear = (s[0] + s[1]) + (s[2] + s[3]);
  std::size_t l_best = 0;
  for (std::size_t l = 1; l < 4; ++l)
    if (best[l] < best[l_best] || (best[l] == best[l_best] && bi[l] < bi[l_best])) l_best = l;
  *nearest2 = best[l_best];
  *nearest_idx = bi[l_best];
}

}  // namespace

// eq. 3 (eq:cost_goal): C_goal = ||p_S - p_goal||
double cost_goal(const Vec3& p_S, const Vec3& p_goal) { return (p_S - p_goal).norm(); }

// eq. 4 (eq:cost_distance): min over the rollout's positions p_j of the distance to the
// path segments, restricted to the local window [seg_first, seg_last).
double cost_path(const RolloutBatch& r, std::size_t i, const GlobalPath& path, std::size_t seg_first,
                 std::size_t seg_last) {
  double best = std::numeric_limits<double>::infinity();
  if (path.segment_count() == 0) {
    for (std::size_t k = 0; k < r.poses_per_rollout; ++k)
      best = std::min(best, (r.position(i, k) - path.waypoints()[0].p_W).norm());
    return best;
  }
  for (std::size_t k = 0; k < r.poses_per_rollout; ++k) {
    const Vec3 p = r.position(i, k);
    for (std::size_t s = seg_first; s < seg_last; ++s) best = std::min(best, segment_squared_distance(path, s, p));
  }
  return std::sqrt(best);
}

double cost_path(const RolloutBatch& r, std::size_t i, const PathDistanceGrid& grid) {
  // The pose with the lowest lower bound first, then the others; a pose whose lower bound
  // cannot beat the running minimum is skipped (its distance is >= the bound >= the minimum),
  // so the result is the full minimum. Up to 64 poses get the ordering; more are plain.
  constexpr std::size_t kMaxOrdered = 64;
  const std::size_t K = r.poses_per_rollout;
  double lb[kMaxOrdered];
  int cell[kMaxOrdered];
  double best2 = std::numeric_limits<double>::infinity(), best = best2;
  if (K > kMaxOrdered) {
    for (std::size_t k = 0; k < K; ++k) {
      const Vec3 p = r.position(i, k);
      double l;
      const int c = grid.locate(p, &l);
      if (l >= best) continue;
      best2 = std::min(best2, grid.squared_distance_in_cell(p, c));
      best = std::sqrt(best2);
    }
    return best;
  }
  std::size_t first = 0;
  for (std::size_t k = 0; k < K; ++k) {
    cell[k] = grid.locate(r.position(i, k), &lb[k]);
    if (lb[k] < lb[first]) first = k;
  }
  best2 = grid.squared_distance_in_cell(r.position(i, first), cell[first]);
  best = std::sqrt(best2);
  for (std::size_t k = 0; k < K; ++k) {
    if (k == first || lb[k] >= best) continue;
    const double d2 = grid.squared_distance_in_cell(r.position(i, k), cell[k]);
    if (d2 < best2) best2 = d2, best = std::sqrt(d2);
  }
  return best;
}

// eq. 5 (eq:heading_distance): C_head = 2 acos(|q_S . q_goal|), dot clamped to [0, 1].
double cost_head(const Quat& q_S, const Quat& q_goal) {
  return 2.0 * std::acos(std::clamp(std::abs(q_S.dot(q_goal)), 0.0, 1.0));
}

// eq. 6 (eq:cost_lookahead): C_look = 1 - n_fwd . t_path, n_fwd the camera axis rotated by
// q_S, t_path the unit vector from p_S to p_look (0 when p_S is at p_look).
double cost_look(const Vec3& p_S, const Quat& q_S, const Vec3& camera_axis_B, const Vec3& p_look) {
  const Vec3 d = p_look - p_S;
  const double n = d.norm();
  if (n < 1e-9) return 0.0;
  return 1.0 - (q_S * camera_axis_B).dot(d / n);
}

// eq. 7 (eq:unified_clearance): sum over O_u points within r_field of p_S of 1/d^2,
// with d guarded below by d_min (d -> 0 would be infinite).
double cost_clear(const Vec3& p_S, const DistanceQuery* unknown, double r_field, double d_min) {
  if (!unknown || unknown->size() == 0) return 0.0;
  double sum = 0.0;
  const double dmin2 = d_min * d_min;
  if (unknown->size() <= kSmallUnknownSet) {
    // Small O_u: a straight loop in point order beats any tree.
    const double rf2 = r_field * r_field;
    for (const Vec3& o : unknown->points()) {
      const double d2 = squared_distance(p_S, o);
      if (d2 < rf2) sum += 1.0 / std::max(d2, dmin2);
    }
    return sum;
  }
  unknown->for_each_within(p_S, r_field, [&](const Vec3& o) { sum += 1.0 / std::max(squared_distance(p_S, o), dmin2); });
  return sum;
}

// eq. 8 (eq:cost_face): C_face = 1 - n_fwd,face . v_obs,face, v_obs the unit vector from
// p_S to the nearest O_u point o_min (0 when O_u is empty or o_min is at p_S).
double cost_face(const Vec3& p_S, const Quat& q_S, const Vec3& camera_axis_B, const DistanceQuery* unknown) {
  if (!unknown || unknown->size() == 0) return 0.0;
  std::size_t idx = 0;
  double d2 = std::numeric_limits<double>::infinity();
  if (unknown->size() <= kSmallUnknownSet) {
    const auto& pts = unknown->points();
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const double dk = squared_distance(p_S, pts[k]);
      if (dk < d2) d2 = dk, idx = k;
    }
  } else {
    d2 = unknown->nearest_squared(p_S, &idx);
  }
  if (!(d2 > 1e-18)) return 0.0;
  const Vec3 v = (unknown->points()[idx] - p_S) / std::sqrt(d2);
  return 1.0 - (q_S * camera_axis_B).dot(v);
}

double cost_path(const CostContext& c, const RolloutBatch& r, std::size_t i) {
  if (!c.path) return 0.0;
  if (c.path_grid && c.path->segment_count() > 0) return cost_path(r, i, *c.path_grid);
  if (c.path_blocks && !c.path_blocks->empty()) return c.path_blocks->cost(r, i);
  return cost_path(r, i, *c.path, c.path_segment_first, c.path_segment_last);
}

namespace {
bool scans_arrays(const CostContext& c) {
  return c.unknown_arrays && c.unknown && c.unknown->size() > kSmallUnknownSet && c.unknown_arrays->n == c.unknown->size();
}
double face_from_nearest(const Vec3& p_S, const Quat& q_S, const CostContext& c, double d2, std::size_t idx) {
  if (!(d2 > 1e-18)) return 0.0;
  const Vec3 v = (c.unknown->points()[idx] - p_S) / std::sqrt(d2);
  return 1.0 - (q_S * c.camera_axis_B).dot(v);
}
}  // namespace

double cost_clear(const Vec3& p_S, const CostContext& c) {
  if (!scans_arrays(c)) return cost_clear(p_S, c.unknown, c.field_radius_m, c.clearance_min_distance_m);
  double cl, d2;
  std::size_t idx;
  scan_unknown(*c.unknown_arrays, p_S, c.field_radius_m * c.field_radius_m,
               c.clearance_min_distance_m * c.clearance_min_distance_m, &cl, &d2, &idx);
  return cl;
}

double cost_face(const Vec3& p_S, const Quat& q_S, const CostContext& c) {
  if (!scans_arrays(c)) return cost_face(p_S, q_S, c.camera_axis_B, c.unknown);
  double cl, d2;
  std::size_t idx;
  scan_unknown(*c.unknown_arrays, p_S, c.field_radius_m * c.field_radius_m,
               c.clearance_min_distance_m * c.clearance_min_distance_m, &cl, &d2, &idx);
  return face_from_nearest(p_S, q_S, c, d2, idx);
}

void cost_clear_face(const Vec3& p_S, const Quat& q_S, const CostContext& c, double* clear, double* face) {
  const DistanceQuery* unknown = c.unknown;
  if (!unknown || unknown->size() == 0) {
    *clear = *face = 0.0;
    return;
  }
  if (scans_arrays(c)) {
    double d2;
    std::size_t idx;
    scan_unknown(*c.unknown_arrays, p_S, c.field_radius_m * c.field_radius_m,
                 c.clearance_min_distance_m * c.clearance_min_distance_m, clear, &d2, &idx);
    *face = face_from_nearest(p_S, q_S, c, d2, idx);
    return;
  }
  if (unknown->size() > kSmallUnknownSet) {
    *clear = cost_clear(p_S, unknown, c.field_radius_m, c.clearance_min_distance_m);
    *face = cost_face(p_S, q_S, c.camera_axis_B, unknown);
    return;
  }
  // The loops of cost_clear and cost_face fused: the same expressions in the same order.
  const double dmin2 = c.clearance_min_distance_m * c.clearance_min_distance_m;
  const double rf2 = c.field_radius_m * c.field_radius_m;
  const auto& pts = unknown->points();
  double sum = 0.0, d2 = std::numeric_limits<double>::infinity();
  std::size_t idx = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const double dk = squared_distance(p_S, pts[k]);
    if (dk < rf2) sum += 1.0 / std::max(dk, dmin2);
    if (dk < d2) d2 = dk, idx = k;
  }
  *clear = sum;
  if (!(d2 > 1e-18)) {
    *face = 0.0;
    return;
  }
  const Vec3 v = (pts[idx] - p_S) / std::sqrt(d2);
  *face = 1.0 - (q_S * c.camera_axis_B).dot(v);
}

namespace {

// The exact form of each term, in CostTermId order: what its CostTerm writes for rollout i
// (the end pose is slot K-1). A new term is a row of kCostTerms plus a row here.
using CostForm = double (*)(const CostContext&, const RolloutBatch&, std::size_t);
struct TermForm {
  CostTermId id;
  CostForm exact;
};
constexpr TermForm kForms[] = {
    {CostTermId::Goal,
     [](const CostContext& c, const RolloutBatch& r, std::size_t i) {
       return cost_goal(r.position(i, r.poses_per_rollout - 1), c.p_goal_W);
     }},
    {CostTermId::Path, [](const CostContext& c, const RolloutBatch& r, std::size_t i) { return cost_path(c, r, i); }},
    {CostTermId::Head,
     [](const CostContext& c, const RolloutBatch& r, std::size_t i) {
       return cost_head(r.orientation(i, r.poses_per_rollout - 1), c.q_goal_W);
     }},
    {CostTermId::Look,
     [](const CostContext& c, const RolloutBatch& r, std::size_t i) {
       const std::size_t k = r.poses_per_rollout - 1;
       return cost_look(r.position(i, k), r.orientation(i, k), c.camera_axis_B, c.p_look_W);
     }},
    {CostTermId::Clear,
     [](const CostContext& c, const RolloutBatch& r, std::size_t i) {
       return cost_clear(r.position(i, r.poses_per_rollout - 1), c);
     }},
    {CostTermId::Face,
     [](const CostContext& c, const RolloutBatch& r, std::size_t i) {
       const std::size_t k = r.poses_per_rollout - 1;
       return cost_face(r.position(i, k), r.orientation(i, k), c);
     }},
};
static_assert(std::size(kForms) == kCostTermCount, "one exact form per row of kCostTerms");
static_assert([] {
  for (std::size_t t = 0; t < kCostTerms.size(); ++t)
    if (kForms[t].id != kCostTerms[t].id) return false;
  return true;
}(), "kForms must list the terms in kCostTerms order");
// cost_clear_face is the fused pass of every EndPoseUnknown term: it knows C_clear and C_face.
static_assert([] {
  for (const auto& t : kCostTerms)
    if ((t.input == CostTermInput::EndPoseUnknown) != (t.id == CostTermId::Clear || t.id == CostTermId::Face))
      return false;
  return true;
}(), "a new EndPoseUnknown term needs its place in cost_clear_face");

template <CostForm Form>
class Term final : public CostTerm {
 public:
  explicit Term(CostTermId id) : id_(id) {}
  CostTermId id() const override { return id_; }
  void score(const CostContext& ctx, const RolloutBatch& r, std::span<const std::uint32_t> indices,
             std::span<double> out) const override {
    for (const std::uint32_t i : indices) out[i] = Form(ctx, r, i);
  }

 private:
  CostTermId id_;
};

}  // namespace

double cost_term(CostTermId id, const CostContext& ctx, const RolloutBatch& r, std::size_t i) {
  return kForms[cost_term_index(id)].exact(ctx, r, i);
}

std::vector<std::unique_ptr<CostTerm>> make_cost_terms() {
  std::vector<std::unique_ptr<CostTerm>> t;
  for_each_cost_term([&](auto I) { t.push_back(std::make_unique<Term<kForms[I].exact>>(kForms[I].id)); });
  return t;
}

}  // namespace omnidwa
