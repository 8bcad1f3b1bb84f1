#pragma once
// Dynamic local map generation (paper section II-B): the static obstacle points within a
// radius of the vehicle, refreshed as it moves, so every query runs on a small set. The
// local set is served by the paper-faithful KD-tree or by the distance-field backend
// (distance_field.hpp; identical answers), optionally rebuilt in the background so that a
// refresh never blocks a planning cycle.
#include <future>
#include <memory>
#include <string>
#include <vector>

#include "omnidwa/distance_field.hpp"
#include "omnidwa/obstacle_map.hpp"

namespace omnidwa {

enum class StaticBackend { KdTree, DistanceField };
const char* to_string(StaticBackend b);

struct LocalMapParams {
  double radius_m = 4.0;            //!< points with |o - centre| < radius are kept
  double refresh_distance_m = 0.5;  //!< start a rebuild when the vehicle moved this far
  StaticBackend backend = StaticBackend::DistanceField;
  double field_cell_m = 0.05;       //!< distance-field cell edge [m]
  //! The field's box is the centre +- this (capped at radius_m; 0 = radius_m). Rollouts stay
  //! within about refresh + slack + |v| H + the vehicle's reach of the centre (~2.7 m by
  //! default); queries nearer the box's edge than the field can decide go to the exact
  //! KD-tree, and points outside the box still count (DistanceFieldParams::clip_to_box), so
  //! decisions never depend on it: only the build time (cells ~ extent^3) and the fallbacks do.
  double field_half_extent_m = 3.0;
  //! Rebuild in a background thread; the old local set stays in use meanwhile. The new one
  //! is swapped in when the vehicle is background_slack_m / 2 from where the build started
  //! (waiting for it if it is not ready: the swap point depends on the trajectory only, so
  //! every run of a flight uses the same local sets), or at once if the vehicle gets
  //! background_slack_m beyond refresh_distance_m.
  bool background = true;
  double background_slack_m = 0.5;
  //! Query balls centred within this of the vehicle see every static point (class LocalMap).
  double exact_reach_m() const { return radius_m - refresh_distance_m - (background ? background_slack_m : 0.0); }
  std::vector<std::string> validate() const;
};

//! Holds the whole static map (O_obs) and the local subset around the last centre.
//! Exactness: while the vehicle is within refresh_distance_m (+ background_slack_m when
//! building in the background) of the local centre, any query ball centred within
//! exact_reach_m() of the vehicle sees exactly the static points the whole map would.
class LocalMap {
 public:
  //! Throws std::invalid_argument for invalid params or a non-finite static point (or one
  //! beyond kMaxObstacleCoordinate_m).
  LocalMap(std::vector<Vec3> static_points_W, LocalMapParams params);
  ~LocalMap();

  //! Keeps the local set valid for a vehicle at p_W (see the class comment); returns true
  //! when a new local set was swapped in. Allocates when it (re)builds. A non-finite p_W
  //! changes nothing (returns false; the planner rejects such a state).
  bool update(const Vec3& p_W);
  //! Builds the local set around p_W now (waits for any background build first). Throws
  //! std::invalid_argument for a non-finite p_W.
  void rebuild(const Vec3& p_W);

  const DistanceQuery& local() const { return *local_; }
  const DistanceQuery& global() const { return *global_; }
  const Vec3& center_W() const { return center_W_; }
  const LocalMapParams& params() const { return params_; }
  double exact_reach_m() const { return params_.exact_reach_m(); }
  std::size_t rebuilds() const { return rebuilds_; }
  std::size_t blocking_waits() const { return waits_; }  //!< times update() had to wait

 private:
  struct Built {
    Vec3 center;
    std::shared_ptr<const DistanceQuery> map;
  };
  Built build(const Vec3& p_W) const;
  void swap_in(Built b);

  LocalMapParams params_;
  std::shared_ptr<KdTreeMap> global_;
  std::shared_ptr<const DistanceQuery> local_;
  std::future<Built> pending_;
  Vec3 pending_at_W_ = Vec3::Zero();  // where the pending build was started
  Vec3 center_W_ = Vec3::Zero();
  bool initialised_ = false;
  std::size_t rebuilds_ = 0, waits_ = 0;
};

}  // namespace omnidwa
