#pragma once
// The global path (6-D waypoints, e.g. RRT* output) and the planner's progress along it:
// the local goal (p_goal, q_goal) a fixed arc length ahead, the look-ahead point p_look a
// waypoint-index offset ahead (paper section II-C), and goal-reached detection.
#include <cstdint>
#include <string>
#include <vector>

#include "omnidwa/geometry.hpp"

namespace omnidwa {

struct Waypoint {
  Vec3 p_W = Vec3::Zero();
  Quat q_W_B = Quat::Identity();  //!< desired body orientation at the waypoint
};

//! Immutable path. Construction validates (throws std::invalid_argument naming the
//! waypoint index and the problem: empty, non-finite, quaternion norm not ~1) and
//! normalises the quaternions. Consecutive duplicate positions are allowed (zero-length
//! segments).
class GlobalPath {
 public:
  GlobalPath() = default;
  explicit GlobalPath(std::vector<Waypoint> waypoints);

  const std::vector<Waypoint>& waypoints() const { return waypoints_; }
  std::size_t size() const { return waypoints_.size(); }
  bool empty() const { return waypoints_.empty(); }
  std::size_t segment_count() const { return waypoints_.size() < 2 ? 0 : waypoints_.size() - 1; }
  //! Arc length at waypoint i [m].
  double arc_length_at(std::size_t i) const { return cumulative_[i]; }
  double length() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  //! Unique per constructed path (lets the planner notice a new path).
  std::uint64_t id() const { return id_; }

  //! Pose on the path at arc length s (clamped to [0, length]); position linearly
  //! interpolated, orientation slerped within the segment.
  Waypoint at_arc_length(double s, std::size_t* segment = nullptr) const;
  //! Segment index holding arc length s (clamped); the last segment for s >= length.
  std::size_t segment_at(double s) const;
  //! Closest point of segment i to p: returns the distance and the arc length there.
  double project_on_segment(std::size_t i, const Vec3& p, double* arc_length) const;

 private:
  std::vector<Waypoint> waypoints_;
  std::vector<double> cumulative_;
  std::uint64_t id_ = 0;
};

struct PathTrackingParams {
  double goal_distance_m = 1.0;      //!< local goal: this far ahead of the progress point
  int lookahead_waypoints = 5;       //!< p_look: waypoint index offset ahead (paper)
  double search_ahead_m = 1.5;       //!< progress may advance at most this far per update
  double goal_tolerance_m = 0.15;    //!< goal reached: position within this of the last waypoint
  double goal_tolerance_rad = 0.2;   //!< ... and orientation within this angle
  std::vector<std::string> validate() const;
};

//! Progress along one path. Monotonic: the projection is searched only on the arc
//! [progress, progress + search_ahead_m], and progress never decreases, so a
//! self-intersection or a hairpin whose other leg is farther along the arc than
//! search_ahead_m cannot make it jump.
class PathTracker {
 public:
  PathTracker() = default;
  explicit PathTracker(const GlobalPath* path, PathTrackingParams params);

  //! Advances progress for vehicle position p_W (no allocation).
  void update(const Vec3& p_W);
  double progress_m() const { return progress_; }
  //! Distance from the last update's position to the path near the progress point.
  double cross_track_m() const { return cross_track_; }
  std::size_t progress_segment() const { return segment_; }
  Waypoint local_goal() const;
  Vec3 lookahead_point() const;
  //! Reference pose at the progress point (for heading-error metrics).
  Waypoint reference() const;
  //! True once the last waypoint is reached within both tolerances (and the progress
  //! point is within goal_distance_m of the path's end).
  bool goal_reached(const Pose& T_W_B) const;
  const GlobalPath* path() const { return path_; }
  //! Points the tracker at an equal copy of its path (same id()), keeping the progress.
  void rebind(const GlobalPath* path) { path_ = path; }
  const PathTrackingParams& params() const { return params_; }

 private:
  const GlobalPath* path_ = nullptr;
  PathTrackingParams params_;
  double progress_ = 0.0;
  double cross_track_ = 0.0;
  std::size_t segment_ = 0;
  bool started_ = false;
};

}  // namespace omnidwa
