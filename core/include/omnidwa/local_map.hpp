#pragma once
// Dynamic local map generation (paper section II-B): the static obstacle points within a
// radius of the vehicle, refreshed as it moves, so every query runs on a small set.
#include <memory>
#include <string>
#include <vector>

#include "omnidwa/obstacle_map.hpp"

namespace omnidwa {

struct LocalMapParams {
  double radius_m = 4.0;              //!< points with |o - centre| < radius are kept
  double refresh_distance_m = 0.5;    //!< rebuild when the vehicle moved this far
  std::vector<std::string> validate() const;
};

//! Holds the whole static map (O_obs) and the local subset around the last centre.
//! Exactness: a query point within (radius_m - refresh_distance_m) of the vehicle sees
//! exactly the same obstacles as the whole map would, up to that distance away
//! (see LocalMap::exact_reach_m()).
class LocalMap {
 public:
  LocalMap(std::vector<Vec3> static_points_W, LocalMapParams params);

  //! Rebuilds the local set if the vehicle moved more than refresh_distance_m since the
  //! last rebuild (or on the first call). Returns true when it rebuilt. Allocates then.
  bool update(const Vec3& p_W);
  //! Forces a rebuild around p_W.
  void rebuild(const Vec3& p_W);

  const DistanceQuery& local() const { return *local_; }
  const DistanceQuery& global() const { return *global_; }
  const Vec3& center_W() const { return center_W_; }
  const LocalMapParams& params() const { return params_; }
  //! How far from the vehicle a sphere may reach, surface included, and still see every
  //! static point: radius_m - refresh_distance_m.
  double exact_reach_m() const { return params_.radius_m - params_.refresh_distance_m; }
  std::size_t rebuilds() const { return rebuilds_; }

 private:
  LocalMapParams params_;
  std::unique_ptr<KdTreeMap> global_;
  std::unique_ptr<KdTreeMap> local_;
  Vec3 center_W_ = Vec3::Zero();
  bool initialised_ = false;
  std::size_t rebuilds_ = 0;
};

}  // namespace omnidwa
