#pragma once
// The dense 6-D waypoint path of the global planner: poses at most spacing_m apart along the
// straight segments of a pose sequence (position linear, orientation slerped), and the check
// that every consecutive pair is a valid motion (pose_validity.hpp).
#include <vector>

#include "omnidwa/global/pose_validity.hpp"
#include "omnidwa/global_path.hpp"

namespace omnidwa::global {

//! Every input pose is kept; each segment gets ceil(length / spacing_m) equal steps.
//! Throws std::invalid_argument for spacing_m <= 0 or an empty input.
std::vector<Waypoint> densify(const std::vector<Pose>& poses, double spacing_m);

//! The first pose and every motion between consecutive waypoints valid at resolution res_m.
bool dense_path_valid(const std::vector<Waypoint>& w, const PoseValidity& validity, double res_m);

}  // namespace omnidwa::global
