#pragma once
// The facing rule (issue 13, deliverable 2; beyond the paper): which O_u points the planner's
// soft terms see. The paper scores every O_u point: Agile weights (eq. 9) face the nearest one
// (eq. 8, C_face) and keep clear of all (eq. 7), so after passing an obstacle the vehicle flies
// backwards, still facing it, until it is out of the trigger radius.
//
//   Paper     every O_u point (today's behaviour, bit for bit);
//   Relevant  only the RELEVANT points: o with (o - p) . d > 0, d the unit direction from the
//             vehicle position p to the path's look-ahead point (ahead along the path), or
//             |o - p| <= |v|^2 / (2 a) + braking_margin_m (within the braking distance, a the
//             smallest linear acceleration limit, v the body velocity). When d is undefined
//             (look-ahead point and local goal at the vehicle) only the braking test applies.
// The relevant subset feeds eqs. 7 and 8, their best-first bounds and the Agile switch (eq. 9,
// agile_trigger_radius_m) through Obstacles::unknown_costs; the whole O_u stays the hard
// constraint (eq. 1). No relevant point: Standard mode, so the vehicle returns to the path
// orientation once the obstacles are behind it.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "omnidwa/obstacle_map.hpp"
#include "omnidwa/vehicle.hpp"

namespace omnidwa {

enum class FacingRule { Paper, Relevant };
const char* to_string(FacingRule r);

struct FacingParams {
  FacingRule rule = FacingRule::Paper;
  double braking_margin_m = 0.5;  //!< Relevant: added to the braking distance
  std::vector<std::string> validate() const;  //!< names "facing.<field>"
};

//! |v|^2 / (2 a_min) + margin, a_min the smallest of the three linear acceleration limits.
double braking_reach_m(const Vec3& v, const Limits& limits, double margin_m);
//! The Relevant test of one point (d_unit unit, or zero: braking test only).
inline bool is_relevant(const Vec3& o_W, const Vec3& p_W, const Vec3& d_unit_W, double reach_m) {
  const Vec3 r = o_W - p_W;
  return r.dot(d_unit_W) > 0.0 || squared_distance(o_W, p_W) <= reach_m * reach_m;
}

//! The per-cycle relevant subset of O_u, as a DistanceQuery. Its KD-tree is rebuilt only when
//! the subset's points change.
class RelevantObstacles {
 public:
  //! The cost set for this cycle: nullptr when every point of `all` is relevant (use `all`),
  //! else the subset (in the order of all.points(); possibly empty).
  const DistanceQuery* update(const DistanceQuery& all, const Vec3& p_W, const Vec3& d_unit_W, double reach_m);
  std::size_t rebuilds() const { return rebuilds_; }
  const DistanceQuery* subset() const { return query_.get(); }

 private:
  std::vector<Vec3> scratch_;
  std::unique_ptr<KdTreeMap> query_;
  std::size_t rebuilds_ = 0;
};

}  // namespace omnidwa
