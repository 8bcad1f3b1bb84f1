#pragma once
// Checks a global path against the static map before it is flown (`omnidwa check-path`, and a
// warning at the start of `omnidwa run`): at poses along the path, the clearance of the
// planner's inflated sphere model (eq. 1: sphere i at pose T collides iff some obstacle point
// lies closer than r_inf,i = r_i + inflation to T c_i).
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include "omnidwa/global_path.hpp"
#include "omnidwa/obstacle_map.hpp"
#include "omnidwa/sim/scenario.hpp"
#include "omnidwa/vehicle.hpp"

namespace omnidwa::io {
class Json;
}

namespace omnidwa::sim {

//! One checked pose of the path.
struct PathPoseClearance {
  double arc_length_m = 0.0;    //!< where on the path
  Pose T_W_B;                   //!< the path's pose there
  double clearance_m = 0.0;     //!< min over spheres of |T c_i - o| - r_inf,i (< 0: in collision)
  std::size_t sphere = 0;       //!< the sphere that has it
  Vec3 obstacle_W = Vec3::Zero();  //!< the nearest obstacle point of that sphere
};

struct PathCheckResult {
  std::size_t poses = 0;              //!< poses checked (every step_m, plus the path's end)
  std::size_t poses_in_collision = 0;
  double step_m = 0.0;
  double path_length_m = 0.0;
  std::size_t map_points = 0;         //!< |O_obs|
  std::optional<PathPoseClearance> first_collision;  //!< the first pose with clearance < 0
  std::optional<PathPoseClearance> narrowest;        //!< the pose of least clearance (none: empty map)
  bool collision_free() const { return !first_collision.has_value(); }
};

//! Poses at arc lengths 0, step_m, 2 step_m, ... and the path's end. step_m > 0 (else
//! std::invalid_argument). The map's points are the voxel centres of O_obs, so clearances are
//! those the planner sees. O(poses x spheres) nearest-point queries.
PathCheckResult check_path(const GlobalPath& path, const VehicleModel& vehicle, const DistanceQuery& map, double step_m);

//! The scenario's path (planned first when `path: {plan}`: the caller does that) against its
//! known meshes' static map (built like run_trial builds it, with the cache in cache_dir).
PathCheckResult check_scenario_path(const ScenarioSpec& spec, const std::filesystem::path& cache_dir, double step_m = 0.05);

//! {"collision_free", "poses", "poses_in_collision", "step_m", "path_length_m", "map_points",
//! "first_collision": null | {...}, "narrowest": null | {"arc_length_m", "position", "orientation",
//! "clearance_m", "sphere", "obstacle"}}.
io::Json path_check_json(const PathCheckResult& r);

//! One line about a pose: "s = 3.10 m, position (2, 0.1, 1.5): clearance -0.120 m (sphere 4,
//! obstacle point (2, 0.8, 1.5))".
std::string describe(const PathPoseClearance& p);

}  // namespace omnidwa::sim
