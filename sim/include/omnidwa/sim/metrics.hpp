#pragma once
// The paper's trial metrics (section III), accumulated sample by sample.
#include <string>
#include <vector>

#include "omnidwa/geometry.hpp"
#include "omnidwa/global_path.hpp"

namespace omnidwa::sim {

//! Blocked (issue 14): stall recovery gave up (the goal is unreachable from there).
enum class Outcome { Success, Collision, Timeout, Stalled, Blocked };
const char* to_string(Outcome o);

struct TrialMetrics {
  double cross_track_mean_m = 0, cross_track_max_m = 0;
  double heading_error_mean_deg = 0;
  double lookahead_error_mean_deg = 0;
  double distance_m = 0;
  double flight_time_s = 0;
  double min_clearance_m = 0;
  double planning_time_mean_ms = 0, planning_time_p50_ms = 0, planning_time_p99_ms = 0, planning_time_max_ms = 0;
  std::size_t samples = 0, planning_cycles = 0;
};

//! Distance from p to the nearest segment of the whole path [m].
double distance_to_path(const GlobalPath& path, const Vec3& p_W, double* arc_length = nullptr);

//! Accumulates one trial. Not thread-safe; allocates for the planning-time list.
class MetricsAccumulator {
 public:
  //! One metrics sample (taken once per planning cycle): cross-track to the whole path,
  //! heading error to the path's reference orientation at the vehicle's projection,
  //! look-ahead error between the camera axis (world) and the direction to p_look.
  void add_sample(const GlobalPath& path, const Pose& T_W_B, const Vec3& camera_axis_W, const Vec3& p_look_W);
  void add_planning_time(double seconds);
  void add_clearance(double clearance_m);
  void add_distance(double meters) { distance_ += meters; }
  TrialMetrics finish(double flight_time_s) const;

 private:
  double sum_ct_ = 0, max_ct_ = 0, sum_head_ = 0, sum_look_ = 0;
  std::size_t n_ = 0;
  double distance_ = 0;
  double min_clearance_ = 1e300;
  std::vector<double> planning_s_;
};

}  // namespace omnidwa::sim
