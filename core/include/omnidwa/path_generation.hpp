#pragma once
// Dense-waypoint global paths of the kind an RRT* planner hands over: waypoints every
// step_m along a smooth curve, each with an orientation.
#include <vector>

#include "omnidwa/global_path.hpp"

namespace omnidwa {

enum class PathOrientation {
  TangentYaw,  //!< yaw along the horizontal tangent, plus the roll profile
  Fixed,       //!< every waypoint takes `fixed_orientation` (then the roll profile)
};

struct PathGenerationParams {
  double step_m = 0.1;  //!< spacing between consecutive waypoints (arc length)
  PathOrientation orientation = PathOrientation::TangentYaw;
  Quat fixed_orientation = Quat::Identity();
  //! Roll [rad] about the body x axis at each control point, interpolated linearly along
  //! the curve (empty = no roll). Size must equal the control-point count when given.
  std::vector<double> roll_rad;
};

//! Centripetal Catmull-Rom spline through the control points (>= 2; a straight line for
//! 2), resampled by arc length every step_m (the last waypoint is the last control point).
//! Throws std::invalid_argument naming the problem for bad input.
GlobalPath make_spline_path(const std::vector<Vec3>& control_points_W, const PathGenerationParams& params);

}  // namespace omnidwa
