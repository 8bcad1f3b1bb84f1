#include "omnidwa/global_path.hpp"
#include "omnidwa/config/planner_settings.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "omnidwa/vehicle.hpp"

namespace omnidwa {
namespace {
std::atomic<std::uint64_t> g_next_path_id{1};
}

GlobalPath::GlobalPath(std::vector<Waypoint> waypoints) : waypoints_(std::move(waypoints)) {
  if (waypoints_.empty()) throw std::invalid_argument("global path: no waypoints");
  for (std::size_t i = 0; i < waypoints_.size(); ++i) {
    auto& w = waypoints_[i];
    if (!all_finite(w.p_W) || !all_finite(w.q_W_B))
      throw std::invalid_argument("global path: waypoint " + std::to_string(i) + " is not finite");
    const double n = w.q_W_B.norm();
    if (std::abs(n - 1.0) > 1e-3)
      throw std::invalid_argument("global path: waypoint " + std::to_string(i) +
                                  " quaternion norm is " + std::to_string(n) + ", not 1");
    w.q_W_B.normalize();
  }
  cumulative_.resize(waypoints_.size());
  cumulative_[0] = 0.0;
  for (std::size_t i = 1; i < waypoints_.size(); ++i)
    cumulative_[i] = cumulative_[i - 1] + (waypoints_[i].p_W - waypoints_[i - 1].p_W).norm();
  id_ = g_next_path_id++;
}

std::size_t GlobalPath::segment_at(double s) const {
  if (segment_count() == 0) return 0;
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - cumulative_.begin()) - 1));
  return std::min(i, segment_count() - 1);
}

Waypoint GlobalPath::at_arc_length(double s, std::size_t* segment) const {
  if (segment_count() == 0) {
    if (segment) *segment = 0;
    return waypoints_.front();
  }
  s = std::clamp(s, 0.0, length());
  const std::size_t i = segment_at(s);
  if (segment) *segment = i;
  const double len = cumulative_[i + 1] - cumulative_[i];
  const double u = len > 0.0 ? std::clamp((s - cumulative_[i]) / len, 0.0, 1.0) : 1.0;
  const auto& a = waypoints_[i];
  const auto& b = waypoints_[i + 1];
  return {a.p_W + u * (b.p_W - a.p_W), a.q_W_B.slerp(u, b.q_W_B)};
}

double GlobalPath::project_on_segment(std::size_t i, const Vec3& p, double* arc_length) const {
  const Vec3& a = waypoints_[i].p_W;
  const Vec3& b = waypoints_[i + 1].p_W;
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double u = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  if (arc_length) *arc_length = cumulative_[i] + u * std::sqrt(l2);
  return (a + u * ab - p).norm();
}

std::vector<std::string> PathTrackingParams::validate() const {
  return config::range_problems(*this, "path_tracking");
}


PathTracker::PathTracker(const GlobalPath* path, PathTrackingParams params)
    : path_(path), params_(params) {}

void PathTracker::update(const Vec3& p) {
  if (!path_ || path_->empty()) return;
  if (path_->segment_count() == 0) {
    cross_track_ = (path_->waypoints()[0].p_W - p).norm();
    started_ = true;
    return;
  }
  // First update: the whole path (initial localisation); afterwards only the arc
  // [progress, progress + search_ahead_m].
  const double s_lo = started_ ? progress_ : 0.0;
  const double s_hi = started_ ? progress_ + params_.search_ahead_m : path_->length();
  const std::size_t i0 = path_->segment_at(s_lo);
  double best_d = std::numeric_limits<double>::infinity(), best_s = s_lo;
  for (std::size_t i = i0; i < path_->segment_count() && path_->arc_length_at(i) <= s_hi; ++i) {
    double s = 0.0;
    double d = path_->project_on_segment(i, p, &s);
    if (s < s_lo || s > s_hi) {
      // Clip to the search arc: the closest admissible point of this segment.
      s = std::clamp(s, s_lo, s_hi);
      d = (path_->at_arc_length(s).p_W - p).norm();
    }
    if (d < best_d) best_d = d, best_s = s;
  }
  progress_ = std::max(progress_, best_s);
  segment_ = path_->segment_at(progress_);
  cross_track_ = best_d;
  started_ = true;
}

Waypoint PathTracker::local_goal() const { return path_->at_arc_length(progress_ + params_.goal_distance_m); }

Vec3 PathTracker::lookahead_point() const {
  const std::size_t last = path_->size() - 1;
  const std::size_t i = std::min(last, segment_ + 1 + static_cast<std::size_t>(params_.lookahead_waypoints));
  return path_->waypoints()[i].p_W;
}

Waypoint PathTracker::reference() const { return path_->at_arc_length(progress_); }

bool PathTracker::goal_reached(const Pose& T) const {
  if (!path_ || path_->empty()) return false;
  const Waypoint& last = path_->waypoints().back();
  return progress_ >= path_->length() - params_.goal_distance_m &&
         (T.p_W - last.p_W).norm() <= params_.goal_tolerance_m &&
         rotation_angle(T.q_W_B, last.q_W_B) <= params_.goal_tolerance_rad;
}

}  // namespace omnidwa
