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
      rng_(seed),
      memory_(config_.supervisor.memory),
      observed_(config_.observed),
      recovery_(config_.recovery),
      disturbance_(config_.prediction.disturbance) {}

AutonomyStack::AutonomyStack(AutonomyStackConfig config, std::vector<Vec3> static_points_W, LocalMapParams map_params,
                             std::uint64_t seed)
    : config_(std::move(config)),
      owned_map_(std::make_unique<LocalMap>(std::move(static_points_W), map_params)),
      map_(owned_map_.get()),
      supervisor_(config_.vehicle, config_.planner, config_.evasion, config_.supervisor),
      unknown_(config_.unknown),
      tracker_(config_.tracker),
      rng_(seed),
      memory_(config_.supervisor.memory),
      observed_(config_.observed),
      recovery_(config_.recovery),
      disturbance_(config_.prediction.disturbance) {}

AutonomyStack::~AutonomyStack() = default;

std::vector<std::string> AutonomyStack::problems() const {
  std::vector<std::string> p = supervisor_.problems();
  for (auto& e : config_.prediction.validate()) p.push_back(std::move(e));
  if (config_.unknown_obstacles)
    for (const auto& e : unknown_.problems()) p.push_back(e);
  for (auto& e : config_.facing.validate()) p.push_back(std::move(e));
  if (config_.planner.braking_rule)
    for (const auto& e : observed_.problems()) p.push_back(e);
  if (config_.recovery.enabled) {  // issue 14
    for (auto& e : config_.recovery.validate()) p.push_back(std::move(e));
    if (!(config_.recovery.trigger_time_s < config_.supervisor.stall_time_s))
      p.push_back("recovery.trigger_time_s must be < supervisor.stall_time_s (" +
                  format_number(config_.supervisor.stall_time_s) + "), got " + format_number(config_.recovery.trigger_time_s));
  }
  if (config_.threat_source == ThreatSource::Tracker) {
    for (const auto& e : tracker_.problems()) p.push_back(e);
    if (!(config_.cluster_tolerance_m > 0.0))
      p.push_back("cluster_tolerance_m must be > 0, got " + format_number(config_.cluster_tolerance_m));
    if (config_.cluster_min_points < 1)
      p.push_back("cluster_min_points must be >= 1, got " + std::to_string(config_.cluster_min_points));
  }
  return p;
}

void AutonomyStack::set_path(GlobalPath path) {
  if (config_.recovery.enabled) {  // issue 14: an equal copy of the mission keeps the detour
    if (path.id() == mission_id_ && recovery_.following_detour()) return;
    mission_id_ = path.id();
    recovery_.set_mission(path);
  }
  path_ = std::move(path);
}

void AutonomyStack::on_depth_frame(double t_s, const std::vector<Vec3>& points_W, const Vec3& origin_W) {
  if (!config_.unknown_obstacles) return;
  unknown_.integrate(points_W, origin_W, t_s, &map_->global());
  track_frame(t_s, points_W, origin_W);
}

void AutonomyStack::on_depth_frame(double t_s, const DepthFrame& frame) {
  if (config_.unknown_obstacles) {
    unknown_.integrate(frame, t_s, &map_->global());
    track_frame(t_s, frame.points_W, frame.T_W_C.p_W);
  }
  if (config_.supervisor.threat_memory) memory_.observe(frame, t_s);
  if ((config_.planner.braking_rule || config_.recovery.enabled) && config_.unknown_obstacles) observed_.add(frame, t_s);
}

void AutonomyStack::track_frame(double t_s, const std::vector<Vec3>& points_W, const Vec3& origin_W) {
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

CycleRecord& AutonomyStack::plan(double t_s, const VehicleState& odometry) { return plan(t_s, odometry, t_s); }

CycleRecord& AutonomyStack::plan(double t_s, const VehicleState& measured, double t_odometry_s) {
  // Issue 15: the odometry watchdog, then latency compensation (state_prediction.hpp).
  const StatePredictionParams& pr = config_.prediction;
  const bool compensate = pr.disturbance.compensation;
  if (compensate) disturbance_.update(t_odometry_s, measured, sent_, pr.latency_s);
  record_.disturbance_W.reset();
  const double age_s = t_s - t_odometry_s;
  odometry_lost_ = !(age_s <= pr.odometry_timeout_s && age_s >= -1e-9);  // NaN or a future stamp: lost too
  if (odometry_lost_ && pr.odometry_loss == OdometryLoss::Brake) {
    SupervisorOutput& out = record_.out;
    out.command = Twist{};
    out.planned = false;
    out.evasion_evaluated = false;
    out.threat_index = -1;
    out.threats_at_risk = 0;
    out.threats_invalid = 0;
    out.transitions_this_step.clear();
    out.message = "odometry lost: the newest is " + format_number(age_s) + " s old (robustness.odometry_timeout_s " +
                  format_number(pr.odometry_timeout_s) + " s): braking to a hover (zero twist) until it returns";
    commands_.push(t_s, out.command);
    if (compensate) sent_.push(t_s, out.command);
    planned_state_ = measured;
    record_.planning_time_s = 0.0;
    record_.t = t_s;
    record_.state = measured;
    record_.threats = 0;
    record_.unknown_points = unknown_.size();
    record_.local_map_points = map_->local().size();
    record_.cross_track_m.reset();
    record_.clearance_m.reset();
    return record_;
  }
  double t_plan = t_s;  // the time the command is planned for
  planned_state_ = measured;
  if (pr.latency_compensation && (pr.latency_s > 0.0 || t_odometry_s < t_s)) {
    t_plan = t_s + pr.latency_s;
    planned_state_ = predict_state(measured, t_odometry_s, t_plan, commands_, pr.latency_s);
  }
  const VehicleState& odometry = planned_state_;
  if (config_.unknown_obstacles) {
    unknown_.expire(t_s);                         // memory: ttl (the paper)
    unknown_.forget_outside(odometry.T_W_B.p_W);  // memory: raycast (no-op for ttl)
  }
  map_->update(odometry.T_W_B.p_W);
  threats_.clear();
  if (config_.threat_source == ThreatSource::Artificial)
    threats_ = external_threats_;
  else if (config_.threat_source == ThreatSource::Tracker)
    threats_ = tracker_.threats(t_s);
  Obstacles obstacles{&map_->local(), config_.unknown_obstacles ? &unknown_.query() : nullptr};
  record_.relevant_unknown_points.reset();
  record_.facing_axis_W = Vec3::Zero();
  if (config_.planner.braking_rule && config_.unknown_obstacles) {
    observed_.expire(t_s);
    obstacles.observed = &observed_;
  }
  Obstacles evasion_obstacles = obstacles;
  const Vec3& p_W = odometry.T_W_B.p_W;
  combined_.reset();
  last_costs_ = nullptr;
  if (config_.supervisor.threat_memory) {
    reported_.swap(threats_);
    memory_.update(t_s, reported_, p_W, threats_);
    evasion_obstacles.static_map = &map_->global();
    volume_.clear();
    memory_.volume_points(t_s, config_.planner.horizon_s, volume_);
    if (!volume_.empty()) {
      if (obstacles.unknown) volume_.insert(volume_.begin(), obstacles.unknown->points().begin(), obstacles.unknown->points().end());
      combined_ = std::make_unique<KdTreeMap>(volume_);
      obstacles.unknown_costs = obstacles.unknown ? obstacles.unknown : &empty_;
      obstacles.unknown = combined_.get();
    }
  }
  if (config_.facing.rule == FacingRule::Relevant && config_.unknown_obstacles && unknown_.size() > 0) {
    Vec3 d = Vec3::Zero();
    if (!path_.empty()) {
      if (path_.id() != facing_path_id_) {
        facing_tracker_ = PathTracker(&path_, config_.planner.path);
        facing_path_id_ = path_.id();
      }
      facing_tracker_.rebind(&path_);
      facing_tracker_.update(p_W);
      if (config_.facing.axis == FacingAxis::Path) {
        d = facing_tracker_.reference().q_W_B * Vec3::UnitX();
      } else {
        d = facing_tracker_.lookahead_point() - p_W;
        if (d.norm() < 1e-6) d = facing_tracker_.local_goal().p_W - p_W;
      }
      d = d.norm() < 1e-6 ? Vec3::Zero() : Vec3(d.normalized());
    }
    const Vec3 v_W = odometry.T_W_B.q_W_B * odometry.twist_B.v_B;
    const double reach = braking_reach_m(v_W, config_.vehicle.limits, config_.facing.braking_margin_m);
    RelevanceTest test{p_W, d, reach, 0.0, Vec3::Zero()};
    const double cone = config_.facing.cone_half_angle_rad;
    test.cos_cone = cone >= kPi / 2 - 1e-12 ? 0.0 : std::cos(cone);
    if (config_.facing.braking_along_motion && v_W.norm() > 0.05) test.v_unit_W = v_W.normalized();
    if (const DistanceQuery* sub = relevant_.update(unknown_.query(), test)) {
      obstacles.unknown_costs = sub;
      last_costs_ = sub;
      record_.relevant_unknown_points = sub->size();
    } else {
      record_.relevant_unknown_points = unknown_.size();
    }
    record_.facing_axis_W = d;
  }
  const auto c0 = std::chrono::steady_clock::now();
  if (compensate) supervisor_.set_extra_inflation(disturbance_.margin_m(t_odometry_s));  // the wind margin
  supervisor_.step(t_plan, odometry, path_, obstacles, evasion_obstacles, threats_, rng_, record_.out);
  if (config_.recovery.enabled && path_recovery_) {  // issue 14: stall recovery
    if (config_.unknown_obstacles) observed_.expire(t_s);
    recovery_.update(t_plan, odometry, record_.out, path_recovery_, &map_->global(),
                     config_.unknown_obstacles ? &unknown_.query() : nullptr,
                     config_.unknown_obstacles ? &observed_ : nullptr, path_);
    if (recovery_.blocked() && record_.out.state != SupervisorState::Stalled)
      supervisor_.block(t_plan, odometry, recovery_.blocked_reason(), record_.out);
  }
  commands_.push(t_s, record_.out.command);  // the prediction: the vehicle flies what was planned
  if (compensate) {  // disturbance compensation: send the planned twist minus the estimated offset
    record_.out.command = disturbance_.compensate(record_.out.command, odometry.T_W_B.q_W_B, config_.vehicle.limits);
    sent_.push(t_s, record_.out.command);
    record_.disturbance_W = disturbance_.compensation_W();
  }
  record_.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
  record_.t = t_s;
  record_.state = measured;
  record_.threats = threats_.size();
  record_.unknown_points = unknown_.size();
  record_.local_map_points = map_->local().size();
  record_.cross_track_m.reset();
  record_.clearance_m.reset();
  return record_;
}

}  // namespace omnidwa
