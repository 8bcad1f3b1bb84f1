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
//! Relevant: the axis of the "ahead" cone. Lookahead: from the vehicle to the path's look-ahead
//! point. Path: the forward (body x) axis of the path's orientation at the progress point, the
//! direction the heading error is measured against.
enum class FacingAxis { Lookahead, Path };
const char* to_string(FacingRule r);

struct FacingParams {
  FacingRule rule = FacingRule::Relevant;
  double braking_margin_m = 0.5;  //!< Relevant: added to the braking distance
  //! Relevant: half-angle of the cone around the direction to the look-ahead point that
  //! counts as ahead [rad]; pi/2 = the half-space in front.
  double cone_half_angle_rad = kPi / 4;
  //! Relevant: the braking-distance test counts only points within the cone around the
  //! direction of motion (moving faster than 0.05 m/s); false = every direction.
  bool braking_along_motion = true;
  FacingAxis axis = FacingAxis::Path;
  std::vector<std::string> validate() const;  //!< names "facing.<field>"
};

//! |v|^2 / (2 a_min) + margin, a_min the smallest of the three linear acceleration limits.
double braking_reach_m(const Vec3& v, const Limits& limits, double margin_m);
//! The Relevant test's inputs for one cycle.
struct RelevanceTest {
  Vec3 p_W = Vec3::Zero();       //!< vehicle position
  Vec3 d_unit_W = Vec3::Zero();  //!< unit direction to the look-ahead point, or zero (braking test only)
  double reach_m = 0.0;          //!< braking distance + margin
  //! "Ahead" is the open cone of half-angle acos(cos_cone) around d_unit; cos_cone <= 0 means
  //! the half-space (o - p) . d > 0 (a 90 deg cone).
  double cos_cone = 0.0;
  //! Unit direction of motion, or zero: the braking test then counts every direction; else only
  //! points within the same cone around it (FacingParams::braking_along_motion).
  Vec3 v_unit_W = Vec3::Zero();
};

inline bool in_cone(const Vec3& r, const Vec3& axis_unit, double cos_cone) {
  const double along = r.dot(axis_unit);
  return cos_cone <= 0.0 ? along > 0.0 : along > r.norm() * cos_cone;
}

//! The Relevant test of one point.
inline bool is_relevant(const Vec3& o_W, const RelevanceTest& t) {
  const Vec3 r = o_W - t.p_W;
  if (in_cone(r, t.d_unit_W, t.cos_cone)) return true;
  if (r.squaredNorm() > t.reach_m * t.reach_m) return false;
  return t.v_unit_W.isZero(0.0) || in_cone(r, t.v_unit_W, t.cos_cone);
}
//! The same with a 90 deg cone and the braking test in every direction.
inline bool is_relevant(const Vec3& o_W, const Vec3& p_W, const Vec3& d_unit_W, double reach_m) {
  return is_relevant(o_W, RelevanceTest{p_W, d_unit_W, reach_m, 0.0, Vec3::Zero()});
}

//! The per-cycle relevant subset of O_u, as a DistanceQuery. Its KD-tree is rebuilt only when
//! the subset's points change.
class RelevantObstacles {
 public:
  //! The cost set for this cycle: nullptr when every point of `all` is relevant (use `all`),
  //! else the subset (in the order of all.points(); possibly empty).
  const DistanceQuery* update(const DistanceQuery& all, const RelevanceTest& test);
  std::size_t rebuilds() const { return rebuilds_; }
  const DistanceQuery* subset() const { return query_.get(); }

 private:
  std::vector<Vec3> scratch_;
  std::unique_ptr<KdTreeMap> query_;
  std::size_t rebuilds_ = 0;
};

}  // namespace omnidwa
