#include "omnidwa/autonomy_stack.hpp"

#include <chrono>
#include <utility>

#include "omnidwa/validation.hpp"

namespace omnidwa {

const char* to_string(ThreatSource s) {
  switch (s) {
    case ThreatSource::None: return "none";
    case ThreatSource::Artificial: return "artificial";
    case ThreatSource::Tracker: return "tracker";
  }
  return "?";
}

AutonomyStack::AutonomyStack(AutonomyStackConfig config, LocalMap& static_map, std::uint64_t seed)
    : config_(std::move(config)),
      map_(&static_map),
      supervisor_(config_.vehicle, config_.planner, config_.evasion, config_.supervisor),
      unknown_(config_.unknown),
      tracker_(config_.tracker),
      rng_(seed) {}

AutonomyStack::AutonomyStack(AutonomyStackConfig config, std::vector<Vec3> static_points_W, LocalMapParams map_params,
                             std::uint64_t seed)
    : config_(std::move(config)),
      owned_map_(std::make_unique<LocalMap>(std::move(static_points_W), map_params)),
      map_(owned_map_.get()),
      supervisor_(config_.vehicle, config_.planner, config_.evasion, config_.supervisor),
      unknown_(config_.unknown),
      tracker_(config_.tracker),
      rng_(seed) {}

AutonomyStack::~AutonomyStack() = default;

std::vector<std::string> AutonomyStack::problems() const {
  std::vector<std::string> p = supervisor_.problems();
  if (config_.unknown_obstacles)
    for (const auto& e : unknown_.problems()) p.push_back(e);
  if (config_.threat_source == ThreatSource::Tracker) {
    for (const auto& e : tracker_.problems()) p.push_back(e);
    if (!(config_.cluster_tolerance_m > 0.0))
      p.push_back("cluster_tolerance_m must be > 0, got " + format_number(config_.cluster_tolerance_m));
    if (config_.cluster_min_points < 1)
      p.push_back("cluster_min_points must be >= 1, got " + std::to_string(config_.cluster_min_points));
  }
  return p;
}

void AutonomyStack::set_path(GlobalPath path) { path_ = std::move(path); }

void AutonomyStack::on_depth_frame(double t_s, const std::vector<Vec3>& points_W, const Vec3& origin_W) {
  if (!config_.unknown_obstacles) return;
  unknown_.integrate(points_W, origin_W, t_s, &map_->global());
  if (config_.threat_source != ThreatSource::Tracker) return;
  frame_unknown_.clear();
  const double thr = config_.unknown.static_detection_threshold_m;
  for (const Vec3& q : points_W)
    if ((q - origin_W).norm() <= config_.unknown.range_max_m && !map_->global().any_closer_than(q, thr))
      frame_unknown_.push_back(q);
  const auto clusters =
      euclidean_clusters(frame_unknown_, config_.cluster_tolerance_m, static_cast<std::size_t>(config_.cluster_min_points));
  std::vector<Vec3> centroids;
  std::vector<double> radii;
  for (const auto& c : clusters) centroids.push_back(c.centroid_W), radii.push_back(c.radius_m);
  tracker_.update(centroids, radii, t_s);
}

void AutonomyStack::on_threats(const std::vector<ThreatMessage>& threats) { external_threats_ = threats; }

CycleRecord& AutonomyStack::plan(double t_s, const VehicleState& odometry) {
  if (config_.unknown_obstacles) unknown_.expire(t_s);
  map_->update(odometry.T_W_B.p_W);
  threats_.clear();
  if (config_.threat_source == ThreatSource::Artificial)
    threats_ = external_threats_;
  else if (config_.threat_source == ThreatSource::Tracker)
    threats_ = tracker_.threats(t_s);
  const Obstacles obstacles{&map_->local(), config_.unknown_obstacles ? &unknown_.query() : nullptr};
  const auto c0 = std::chrono::steady_clock::now();
  supervisor_.step(t_s, odometry, path_, obstacles, threats_, rng_, record_.out);
  record_.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
  record_.t = t_s;
  record_.state = odometry;
  record_.threats = threats_.size();
  record_.unknown_points = unknown_.size();
  record_.local_map_points = map_->local().size();
  record_.cross_track_m.reset();
  record_.clearance_m.reset();
  return record_;
}

}  // namespace omnidwa
