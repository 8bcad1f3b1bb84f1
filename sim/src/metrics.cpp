#include "omnidwa/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace omnidwa::sim {

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::Success: return "success";
    case Outcome::Collision: return "collision";
    case Outcome::Timeout: return "timeout";
    case Outcome::Stalled: return "stalled";
    case Outcome::Blocked: return "blocked";
  }
  return "?";
}

double distance_to_path(const GlobalPath& path, const Vec3& p, double* arc_length) {
  if (path.segment_count() == 0) {
    if (arc_length) *arc_length = 0.0;
    return path.empty() ? std::numeric_limits<double>::infinity() : (path.waypoints()[0].p_W - p).norm();
  }
  double best = std::numeric_limits<double>::infinity(), best_s = 0.0;
  for (std::size_t i = 0; i < path.segment_count(); ++i) {
    double s = 0.0;
    const double d = path.project_on_segment(i, p, &s);
    if (d < best) best = d, best_s = s;
  }
  if (arc_length) *arc_length = best_s;
  return best;
}

void MetricsAccumulator::add_sample(const GlobalPath& path, const Pose& T, const Vec3& camera_axis_W,
                                    const Vec3& p_look_W) {
  double s = 0.0;
  const double ct = distance_to_path(path, T.p_W, &s);
  const Waypoint ref = path.at_arc_length(s);
  sum_ct_ += ct;
  max_ct_ = std::max(max_ct_, ct);
  sum_head_ += rotation_angle(T.q_W_B, ref.q_W_B);
  const Vec3 d = p_look_W - T.p_W;
  double look = 0.0;
  if (d.norm() > 1e-9) look = std::acos(std::clamp(camera_axis_W.normalized().dot(d.normalized()), -1.0, 1.0));
  sum_look_ += look;
  ++n_;
}

void MetricsAccumulator::add_planning_time(double seconds) { planning_s_.push_back(seconds); }

void MetricsAccumulator::add_clearance(double c) { min_clearance_ = std::min(min_clearance_, c); }

TrialMetrics MetricsAccumulator::finish(double flight_time_s) const {
  TrialMetrics m;
  constexpr double kDeg = 180.0 / kPi;
  if (n_ > 0) {
    m.cross_track_mean_m = sum_ct_ / n_;
    m.cross_track_max_m = max_ct_;
    m.heading_error_mean_deg = sum_head_ / n_ * kDeg;
    m.lookahead_error_mean_deg = sum_look_ / n_ * kDeg;
  }
  m.samples = n_;
  m.distance_m = distance_;
  m.flight_time_s = flight_time_s;
  m.min_clearance_m = min_clearance_;
  m.planning_cycles = planning_s_.size();
  if (!planning_s_.empty()) {
    std::vector<double> t = planning_s_;
    std::sort(t.begin(), t.end());
    double sum = 0;
    for (double x : t) sum += x;
    m.planning_time_mean_ms = sum / t.size() * 1e3;
    // p50, p99: nearest-rank (ceil(q n)-th smallest).
    m.planning_time_p50_ms = t[std::max<std::size_t>(static_cast<std::size_t>(std::ceil(0.5 * t.size())), 1) - 1] * 1e3;
    const std::size_t rank = static_cast<std::size_t>(std::ceil(0.99 * t.size()));
    m.planning_time_p99_ms = t[std::min(t.size(), std::max<std::size_t>(rank, 1)) - 1] * 1e3;
    m.planning_time_max_ms = t.back() * 1e3;
  }
  return m;
}

}  // namespace omnidwa::sim
