// PlannerBridge (bridge.hpp): the AutonomyStack built from a scenario file, behind the
// C++17-clean header. C++20; only converts.
#include "omnidwa_ros/bridge.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

#include "omnidwa/autonomy_stack.hpp"
#include "omnidwa/global/detour_planner.hpp"
#include "omnidwa/io/json.hpp"
#include "omnidwa/io/log_schema.hpp"
#include "omnidwa/io/map_cache.hpp"
#include "omnidwa/local_map.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa/sim/scenario_runner.hpp"
#include "omnidwa/validation.hpp"

namespace omnidwa_ros {
namespace {

using omnidwa::Vec3;

Vec3 to_eigen(const Vec3d& a) { return Vec3(a[0], a[1], a[2]); }
Vec3d to_array(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
omnidwa::Quat to_eigen(const QuatD& q) { return omnidwa::Quat(q.w, q.x, q.y, q.z); }
QuatD to_quat(const omnidwa::Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }

std::string triple(const Vec3d& a) {
  return "(" + omnidwa::format_number(a[0]) + ", " + omnidwa::format_number(a[1]) + ", " + omnidwa::format_number(a[2]) + ")";
}
bool finite3(const Vec3d& a) { return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]); }

omnidwa::CostWeights to_weights(const Weights& w) {
  omnidwa::CostWeights c;
  for (const auto& t : omnidwa::kCostTerms) c.*t.weight = w[static_cast<std::size_t>(t.id)];
  return c;
}
Weights from_weights(const omnidwa::CostWeights& c) {
  Weights w{};
  for (const auto& t : omnidwa::kCostTerms) w[static_cast<std::size_t>(t.id)] = c.*t.weight;
  return w;
}

// The same mapping as sim::run_trial (one function): the node flies what `omnidwa run` flies.
omnidwa::AutonomyStackConfig stack_config(const omnidwa::sim::ScenarioSpec& spec) {
  return omnidwa::sim::autonomy_stack_config(spec);
}

}  // namespace

std::string odometry_problem(const PoseD& T, const TwistD& tw) {
  if (!finite3(T.p_W)) return "odometry: non-finite position " + triple(T.p_W);
  const QuatD& q = T.q_W_B;
  if (!(std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)))
    return "odometry: non-finite orientation quaternion";
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (std::abs(n - 1.0) > omnidwa::kQuatNormTolerance)
    return "odometry: orientation quaternion norm " + omnidwa::format_number(n) + " is not 1 (tolerance " +
           omnidwa::format_number(omnidwa::kQuatNormTolerance) + ")";
  if (!finite3(tw.v_B)) return "odometry: non-finite linear velocity " + triple(tw.v_B);
  if (!finite3(tw.omega_B)) return "odometry: non-finite angular velocity " + triple(tw.omega_B);
  return "";
}

std::string path_problem(const std::vector<PoseD>& poses) {
  if (poses.empty()) return "path: empty (no poses)";
  std::vector<omnidwa::Waypoint> w;
  w.reserve(poses.size());
  for (const auto& p : poses) w.push_back({to_eigen(p.p_W), to_eigen(p.q_W_B)});
  try {
    omnidwa::GlobalPath check(std::move(w));
  } catch (const std::exception& e) {
    return std::string("path: ") + e.what();
  }
  return "";
}

std::string cloud_problem(const std::vector<Vec3d>& points) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!finite3(points[i]))
      return "cloud: point " + std::to_string(i) + " of " + std::to_string(points.size()) + " is not finite " + triple(points[i]);
  return "";
}

struct PlannerBridge::Impl {
  PlannerSettings settings;
  omnidwa::sim::ScenarioSpec spec;
  std::unique_ptr<omnidwa::LocalMap> map;
  std::unique_ptr<omnidwa::global::DetourPlanner> detours;
  std::unique_ptr<omnidwa::AutonomyStack> stack;
  std::uint64_t seed = 1;
  omnidwa::GlobalPath path;  // the path set (empty: none)
  omnidwa::CostWeights standard, agile;
  CycleResult result;
  mutable omnidwa::RolloutLog rollout_log;  // fill_markers scratch
  std::unique_ptr<omnidwa::io::JsonLinesWriter> log;

  void build_stack() {
    omnidwa::AutonomyStackConfig c = stack_config(spec);
    c.planner.standard = standard;
    c.planner.agile = agile;
    stack = std::make_unique<omnidwa::AutonomyStack>(std::move(c), *map, seed);
    omnidwa::global::GlobalPlannerParams dp;
    dp.seed = seed;
    detours = std::make_unique<omnidwa::global::DetourPlanner>(spec.vehicle, dp);
    if (spec.recovery.enabled) stack->set_path_recovery(detours.get());
    omnidwa::throw_if_invalid(stack->problems(), "scenario '" + spec.name + "'");
    if (!path.empty()) stack->set_path(path);
  }
};

PlannerBridge::PlannerBridge(const PlannerSettings& s) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.settings = s;
  try {
    m.spec = omnidwa::sim::load_scenario(s.scenario_file, s.overrides);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("scenario file: ") + e.what());
  }
  m.seed = s.seed >= 0 ? static_cast<std::uint64_t>(s.seed) : m.spec.seed;
  std::vector<Vec3> static_points;
  if (!m.spec.world.known_meshes.empty()) {
    // The static-map cache of `omnidwa run` (io::default_cache_dir) unless told otherwise.
    const std::filesystem::path dir = s.cache_dir == "none" ? std::filesystem::path()
                                      : s.cache_dir.empty()  ? omnidwa::io::default_cache_dir()
                                                             : std::filesystem::path(s.cache_dir);
    omnidwa::io::MapCacheOptions cache{dir, m.spec.map_cache && !dir.empty()};
    static_points = omnidwa::io::build_static_map_entries(m.spec.world.known_meshes, m.spec.map, cache);
  }
  m.map = std::make_unique<omnidwa::LocalMap>(std::move(static_points), m.spec.local_map);
  m.standard = m.spec.planner.standard;
  m.agile = m.spec.planner.agile;
  m.build_stack();
  if (!s.log_file.empty()) m.log = std::make_unique<omnidwa::io::JsonLinesWriter>(s.log_file);  // throws naming the file
}

PlannerBridge::~PlannerBridge() = default;

std::string PlannerBridge::set_path(const std::vector<PoseD>& poses) {
  if (std::string why = path_problem(poses); !why.empty()) return why;
  std::vector<omnidwa::Waypoint> w;
  for (const auto& p : poses) w.push_back({to_eigen(p.p_W), to_eigen(p.q_W_B)});
  // The same poses again (a latched topic re-sent, the service called twice) keep the
  // planner's progress; anything else is a new path.
  const auto& cur = impl_->path.waypoints();
  bool same = !impl_->path.empty() && cur.size() == w.size();
  for (std::size_t i = 0; same && i < w.size(); ++i) {
    omnidwa::Waypoint probe = omnidwa::GlobalPath({w[i]}).waypoints().front();  // normalised like the path's
    same = probe.p_W == cur[i].p_W && probe.q_W_B.coeffs() == cur[i].q_W_B.coeffs();
  }
  if (same) return "";
  impl_->path = omnidwa::GlobalPath(std::move(w));
  impl_->stack->set_path(impl_->path);
  return "";
}

void PlannerBridge::clear_path() {
  impl_->path = omnidwa::GlobalPath();
  impl_->stack->set_path(impl_->path);
}

bool PlannerBridge::has_path() const { return !impl_->path.empty(); }

std::vector<PoseD> PlannerBridge::scenario_path() const {
  std::vector<PoseD> out;
  for (const auto& w : impl_->spec.path.waypoints()) out.push_back({to_array(w.p_W), to_quat(w.q_W_B)});
  return out;
}

void PlannerBridge::on_cloud(double t_s, const std::vector<Vec3d>& points_W, const Vec3d& origin_W) {
  std::vector<Vec3> pts;
  pts.reserve(points_W.size());
  for (const auto& p : points_W) pts.push_back(to_eigen(p));
  impl_->stack->on_depth_frame(t_s, pts, to_eigen(origin_W));
}

void PlannerBridge::on_threats(const std::vector<ThreatD>& threats) {
  std::vector<omnidwa::ThreatMessage> m;
  for (const auto& t : threats)
    m.push_back({to_eigen(t.p_W), to_eigen(t.v_W), t.stamp_s, t.radius_m, omnidwa::Mat6::Zero(), t.id});
  impl_->stack->on_threats(m);
}

const CycleResult& PlannerBridge::plan(double t_s, const PoseD& T, const TwistD& tw) {
  Impl& m = *impl_;
  const omnidwa::VehicleState vs{{to_eigen(T.p_W), to_eigen(T.q_W_B)}, {to_eigen(tw.v_B), to_eigen(tw.omega_B)}};
  const omnidwa::CycleRecord& c = m.stack->plan(t_s, vs);
  if (m.log) omnidwa::io::write_cycle(*m.log, c);
  const omnidwa::SupervisorOutput& out = c.out;
  CycleResult& r = m.result;
  r.command_B = {to_array(out.command.v_B), to_array(out.command.omega_B)};
  r.state = omnidwa::to_string(out.state);
  r.mode = omnidwa::to_string(out.mode);
  r.planned = out.planned;
  r.plan_status = out.planned ? omnidwa::to_string(out.plan.status) : "";
  r.message = !out.message.empty() ? out.message : out.planned ? out.plan.message : "";
  r.goal_reached = out.state == omnidwa::SupervisorState::GoalReached;
  const omnidwa::PlanResult& p = out.plan;
  for (std::size_t i = 0; i < 6; ++i) {
    r.costs[i] = out.planned ? p.best_costs[i] : 0.0;
    r.weighted[i] = out.planned ? p.best_weighted[i] : 0.0;
  }
  r.total = out.planned ? p.best_total : 0.0;
  const omnidwa::PlanCounts k = out.planned ? p.counts : omnidwa::PlanCounts{};
  r.sampled = k.sampled;
  r.evaluated = k.evaluated;
  r.feasible = k.feasible;
  r.pruned = k.pruned;
  r.rejected_static = k.rejected_static;
  r.rejected_unknown = k.rejected_unknown;
  r.rejected_tilt = k.rejected_tilt;
  r.rejected_unobserved = k.rejected_unobserved;
  r.planning_time_s = c.planning_time_s;
  r.progress_m = out.planned ? p.progress_m : r.progress_m;
  r.path_length_m = m.stack->path().length();
  r.threats = c.threats;
  r.threats_at_risk = out.threats_at_risk;
  r.unknown_points = c.unknown_points;
  r.transitions.clear();
  for (const auto& tr : out.transitions_this_step) r.transitions.push_back(omnidwa::io::transition_text(tr));
  return r;
}

void PlannerBridge::fill_markers(CycleResult& r) const {
  const Impl& m = *impl_;
  const omnidwa::CycleRecord& c = m.stack->last_cycle();
  const omnidwa::Pose& T = c.state.T_W_B;
  r.sphere_centres_W.clear();
  r.sphere_radii_m.clear();
  const omnidwa::VehicleModel& v = m.spec.vehicle;
  for (std::size_t i = 0; i < v.spheres.size(); ++i) {
    r.sphere_centres_W.push_back(to_array(T.transform(v.spheres[i].center_B)));
    r.sphere_radii_m.push_back(v.inflated_radius(i));
  }
  r.rollouts.clear();
  const omnidwa::Planner& planner = m.stack->supervisor().planner();
  if (c.out.planned && m.settings.marker_rollouts > 0) {
    omnidwa::RolloutLog& log = m.rollout_log;
    planner.log_rollouts(static_cast<std::size_t>(m.settings.marker_rollouts), log);
    const std::size_t P = log.poses_per_rollout;
    for (std::size_t j = 0; j < log.rollouts.size(); ++j) {
      RolloutViz viz;
      const auto& lr = log.rollouts[j];
      viz.total = lr.total;
      viz.rejected = lr.rejection != omnidwa::RolloutRejection::None;
      viz.chosen = lr.kind == omnidwa::LoggedRolloutKind::Chosen;
      viz.p_W.push_back(to_array(T.p_W));
      for (std::size_t k = 0; k < P; ++k) viz.p_W.push_back(to_array(log.poses[j * P + k].p_W));
      r.rollouts.push_back(std::move(viz));
    }
  }
  r.unknown_W.clear();
  const auto& u = m.stack->unknown_obstacles().points();
  const std::size_t max = static_cast<std::size_t>(std::max(1, m.settings.max_unknown_markers));
  const std::size_t stride = std::max<std::size_t>(1, (u.size() + max - 1) / max);
  for (std::size_t i = 0; i < u.size(); i += stride) r.unknown_W.push_back(to_array(u[i]));
  if (c.out.planned) {
    r.local_goal_W = to_array(c.out.plan.local_goal.p_W);
    r.lookahead_W = to_array(c.out.plan.lookahead_point);
  }
}

void PlannerBridge::reset() { impl_->build_stack(); }

Weights PlannerBridge::weights(bool agile) const { return from_weights(agile ? impl_->agile : impl_->standard); }

std::string PlannerBridge::set_weights(const Weights& standard, const Weights& agile) {
  const omnidwa::CostWeights s = to_weights(standard), a = to_weights(agile);
  const std::vector<std::string> p = impl_->stack->set_weights(s, a);
  if (!p.empty()) {
    std::string all;
    for (const auto& e : p) all += (all.empty() ? "" : "; ") + e;
    return all;
  }
  impl_->standard = s;
  impl_->agile = a;
  return "";
}

double PlannerBridge::period_s() const { return impl_->spec.planner.period_s; }
bool PlannerBridge::camera() const { return impl_->spec.perception.camera; }
bool PlannerBridge::threats_artificial() const {
  return impl_->spec.threats.source == omnidwa::sim::ThreatSpec::Artificial;
}
std::string PlannerBridge::scenario_name() const { return impl_->spec.name; }
std::vector<std::string> PlannerBridge::cost_term_names() const {
  std::vector<std::string> n;
  for (const auto& t : omnidwa::kCostTerms) n.push_back(t.name);
  return n;
}

}  // namespace omnidwa_ros
