#include "omnidwa/sim/scenario_io.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "detail/yaml_strict.hpp"
#include "omnidwa/io/vehicle_io.hpp"
#include "omnidwa/io/yaml_util.hpp"
#include "omnidwa/path_generation.hpp"

namespace omnidwa::sim {
namespace {

using io::ConfigError;
using io::detail::StrictMap;
using io::detail::Value;

constexpr double kDeg = kPi / 180.0;

std::filesystem::path resolve(const std::filesystem::path& base, const Value& v) {
  std::filesystem::path p = v.as_string();
  if (p.is_relative()) p = base / p;
  return p.lexically_normal();
}

Waypoint read_waypoint(const Value& v) {
  StrictMap m = v.as_map();
  Waypoint w;
  w.p_W = m.required("position").as_vec3();
  if (auto q = m.optional("orientation")) w.q_W_B = q->as_quat();
  m.finish();
  return w;
}

Pose read_pose(const Value& v) {
  const Waypoint w = read_waypoint(v);
  return {w.p_W, w.q_W_B};
}

void read_weights(const Value& v, CostWeights& w) {
  StrictMap m = v.as_map();
  if (auto x = m.optional("goal")) w.goal = x->as_double();
  if (auto x = m.optional("path")) w.path = x->as_double();
  if (auto x = m.optional("head")) w.head = x->as_double();
  if (auto x = m.optional("look")) w.look = x->as_double();
  if (auto x = m.optional("clear")) w.clear = x->as_double();
  if (auto x = m.optional("face")) w.face = x->as_double();
  m.finish();
}

void read_planner(const Value& v, PlannerConfig& c) {
  StrictMap m = v.as_map();
  if (auto x = m.optional("period_s")) c.period_s = x->as_double();
  if (auto x = m.optional("horizon_s")) c.horizon_s = x->as_double();
  if (auto x = m.optional("poses_per_rollout")) c.poses_per_rollout = x->as_int();
  if (auto x = m.optional("threads")) c.threads = x->as_int();
  if (auto x = m.optional("agile_mode")) c.agile_mode_enabled = x->as_bool();
  if (auto x = m.optional("agile_trigger_radius_m")) c.agile_trigger_radius_m = x->as_double();
  if (auto x = m.optional("unknown_as_hard_constraint")) c.unknown_as_hard_constraint = x->as_bool();
  if (auto x = m.optional("field_radius_m")) c.field_radius_m = x->as_double();
  if (auto x = m.optional("clearance_min_distance_m")) c.clearance_min_distance_m = x->as_double();
  if (auto x = m.optional("path_window_behind_m")) c.path_window_behind_m = x->as_double();
  if (auto x = m.optional("path_window_ahead_m")) c.path_window_ahead_m = x->as_double();
  if (auto x = m.optional("prune_by_cost_bound")) c.prune_by_cost_bound = x->as_bool();
  if (auto x = m.optional("best_first")) c.best_first = x->as_bool();
  if (auto x = m.optional("sampler")) {
    StrictMap s = x->as_map();
    if (auto k = s.optional("kind")) c.sampler.kind = k->as_one_of({"adaptive", "uniform"}) == "uniform" ? SamplerKind::Uniform : SamplerKind::Adaptive;
    if (auto k = s.optional("samples")) c.sampler.samples = k->as_int();
    if (auto k = s.optional("exploration_ratio")) c.sampler.exploration_ratio = k->as_double();
    if (auto k = s.optional("focused_ratio")) c.sampler.focused_ratio = k->as_double();
    if (auto k = s.optional("boundary_ratio")) c.sampler.boundary_ratio = k->as_double();
    if (auto k = s.optional("focused_sigma")) c.sampler.focused_sigma = k->as_double();
    if (auto k = s.optional("parallel_streams")) c.sampler.parallel_streams = k->as_bool();
    s.finish();
  }
  if (auto x = m.optional("weights")) {
    StrictMap w = x->as_map();
    if (auto k = w.optional("standard")) read_weights(*k, c.standard);
    if (auto k = w.optional("agile")) read_weights(*k, c.agile);
    w.finish();
  }
  if (auto x = m.optional("path_tracking")) {
    StrictMap p = x->as_map();
    if (auto k = p.optional("goal_distance_m")) c.path.goal_distance_m = k->as_double();
    if (auto k = p.optional("lookahead_waypoints")) c.path.lookahead_waypoints = k->as_int();
    if (auto k = p.optional("search_ahead_m")) c.path.search_ahead_m = k->as_double();
    if (auto k = p.optional("goal_tolerance_m")) c.path.goal_tolerance_m = k->as_double();
    if (auto k = p.optional("goal_tolerance_deg")) c.path.goal_tolerance_rad = k->as_double() * kDeg;
    p.finish();
  }
  if (auto x = m.optional("collision")) {
    StrictMap p = x->as_map();
    if (auto k = p.optional("bounding_sphere_early_out")) c.collision.bounding_sphere_early_out = k->as_bool();
    if (auto k = p.optional("rollout_bound_early_out")) c.collision.rollout_bound_early_out = k->as_bool();
    p.finish();
  }
  m.finish();
}

GlobalPath read_path(const Value& v, const std::filesystem::path& base) {
  StrictMap m = v.as_map();
  const bool has_w = m.has("waypoints"), has_f = m.has("file"), has_s = m.has("spline");
  if (int(has_w) + int(has_f) + int(has_s) != 1) v.fail("give exactly one of 'waypoints', 'file' or 'spline'");
  GlobalPath path;
  try {
    if (has_w) {
      std::vector<Waypoint> w;
      for (const auto& e : m.required("waypoints").as_seq()) w.push_back(read_waypoint(e));
      path = GlobalPath(std::move(w));
    } else if (has_f) {
      path = load_path_file(resolve(base, m.required("file")));
    } else {
      const Value sv = m.required("spline");
      StrictMap s = sv.as_map();
      std::vector<Vec3> cp;
      for (const auto& e : s.required("control_points").as_seq()) cp.push_back(e.as_vec3());
      PathGenerationParams g;
      if (auto k = s.optional("step_m")) g.step_m = k->as_double();
      if (auto k = s.optional("orientation"))
        g.orientation = k->as_one_of({"tangent_yaw", "fixed"}) == "fixed" ? PathOrientation::Fixed : PathOrientation::TangentYaw;
      if (auto k = s.optional("fixed_orientation")) g.fixed_orientation = k->as_quat();
      if (auto k = s.optional("roll_deg"))
        for (double r : k->as_doubles()) g.roll_rad.push_back(r * kDeg);
      s.finish();
      try {
        path = make_spline_path(cp, g);
      } catch (const std::invalid_argument& e) {
        sv.fail(e.what());
      }
    }
  } catch (const std::invalid_argument& e) {
    v.fail(e.what());
  }
  m.finish();
  return path;
}

void read_world(const Value& v, const std::filesystem::path& base, WorldSpec& w) {
  StrictMap m = v.as_map();
  if (auto x = m.optional("known_meshes"))
    for (const auto& e : x->as_seq()) w.known_meshes.push_back(resolve(base, e));
  if (auto x = m.optional("unknown_meshes"))
    for (const auto& e : x->as_seq()) w.unknown_meshes.push_back(resolve(base, e));
  if (auto x = m.optional("unknown_boxes"))
    for (const auto& e : x->as_seq()) {
      StrictMap b = e.as_map();
      BoxSpec s;
      s.center_W = b.required("center").as_vec3();
      s.size_m = b.required("size").as_vec3();
      if (auto q = b.optional("orientation")) s.q_W = q->as_quat();
      b.finish();
      if (!(s.size_m.array() > 0).all()) e.fail("size must be > 0 on every axis");
      w.unknown_boxes.push_back(s);
    }
  if (auto x = m.optional("moving_obstacles"))
    for (const auto& e : x->as_seq()) {
      StrictMap b = e.as_map();
      MovingObstacleSpec s;
      s.kind = b.required("kind").as_one_of({"sphere", "box"}) == "box" ? MovingObstacleSpec::Box : MovingObstacleSpec::Sphere;
      s.p0_W = b.required("position").as_vec3();
      s.v_W = b.required("velocity").as_vec3();
      if (auto k = b.optional("radius_m")) s.radius_m = k->as_double();
      if (auto k = b.optional("size")) s.size_m = k->as_vec3();
      if (auto k = b.optional("start_time_s")) s.start_time_s = k->as_double();
      b.finish();
      w.moving.push_back(s);
    }
  m.finish();
}

void read_simulation(const Value& v, SimulationSpec& s) {
  StrictMap m = v.as_map();
  if (auto x = m.optional("timeout_s")) s.timeout_s = x->as_double();
  if (auto x = m.optional("stall_time_s")) s.stall_time_s = x->as_double();
  if (auto x = m.optional("stall_progress_m")) s.stall_progress_m = x->as_double();
  if (auto x = m.optional("ground_truth_cap_m")) s.ground_truth_cap_m = x->as_double();
  if (auto x = m.optional("ground_truth_skip")) s.ground_truth.enabled = x->as_bool();
  if (auto x = m.optional("ground_truth_tolerance_m")) s.ground_truth.tolerance_m = x->as_double();
  if (auto x = m.optional("ground_truth_tolerance_fraction")) s.ground_truth.tolerance_fraction = x->as_double();
  if (auto x = m.optional("ground_truth_contact_band_m")) s.ground_truth.contact_band_m = x->as_double();
  if (auto x = m.optional("ground_truth_max_interval_s")) s.ground_truth.max_interval_s = x->as_double();
  if (auto x = m.optional("latency")) {
    StrictMap l = x->as_map();
    if (auto k = l.optional("mode")) s.latency.mode = k->as_one_of({"fixed", "measured"}) == "measured" ? LatencySpec::Measured : LatencySpec::Fixed;
    if (auto k = l.optional("fixed_s")) s.latency.fixed_s = k->as_double();
    l.finish();
  }
  m.finish();
}

void read_perception(const Value& v, PerceptionSpec& ps) {
  StrictMap m = v.as_map();
  if (auto x = m.optional("camera")) ps.camera = x->as_bool();
  if (auto x = m.optional("camera_params")) {
    StrictMap c = x->as_map();
    auto& cp = ps.camera_params;
    if (auto k = c.optional("width_px")) cp.width_px = k->as_int();
    if (auto k = c.optional("height_px")) cp.height_px = k->as_int();
    if (auto k = c.optional("horizontal_fov_deg")) cp.horizontal_fov_deg = k->as_double();
    if (auto k = c.optional("min_range_m")) cp.min_range_m = k->as_double();
    if (auto k = c.optional("max_range_m")) cp.max_range_m = k->as_double();
    if (auto k = c.optional("rate_hz")) cp.rate_hz = k->as_double();
    if (auto k = c.optional("noise_stddev_m")) cp.noise_stddev_m = k->as_double();
    if (auto k = c.optional("noise_per_m2")) cp.noise_per_m2 = k->as_double();
    if (auto k = c.optional("pixel_stride")) cp.pixel_stride = k->as_int();
    c.finish();
  }
  if (auto x = m.optional("unknown")) {
    StrictMap u = x->as_map();
    auto& up = ps.unknown;
    if (auto k = u.optional("range_min_m")) up.range_min_m = k->as_double();
    if (auto k = u.optional("range_max_m")) up.range_max_m = k->as_double();
    if (auto k = u.optional("voxel_size_m")) up.voxel_size_m = k->as_double();
    if (auto k = u.optional("static_detection_threshold_m")) up.static_detection_threshold_m = k->as_double();
    if (auto k = u.optional("ttl_s")) up.ttl_s = k->as_double();
    if (auto k = u.optional("max_voxels")) up.max_voxels = static_cast<std::size_t>(k->as_int64());
    u.finish();
  }
  m.finish();
}

void read_threats(const Value& v, ThreatSpec& t) {
  StrictMap m = v.as_map();
  if (auto x = m.optional("source")) {
    const std::string src = x->as_one_of({"none", "artificial", "tracker"});
    t.source = src == "none" ? ThreatSpec::None : src == "artificial" ? ThreatSpec::Artificial : ThreatSpec::Tracker;
  }
  if (auto x = m.optional("latency_s")) t.latency_s = x->as_double();
  if (auto x = m.optional("position_noise_m")) t.position_noise_m = x->as_double();
  if (auto x = m.optional("velocity_noise_mps")) t.velocity_noise_mps = x->as_double();
  if (auto x = m.optional("cluster_tolerance_m")) t.cluster_tolerance_m = x->as_double();
  if (auto x = m.optional("cluster_min_points")) t.cluster_min_points = x->as_int();
  if (auto x = m.optional("tracker")) {
    StrictMap k = x->as_map();
    auto& tp = t.tracker;
    if (auto y = k.optional("gate_chi2")) tp.gate_chi2 = y->as_double();
    if (auto y = k.optional("confirm_hits")) tp.confirm_hits = y->as_int();
    if (auto y = k.optional("max_misses")) tp.max_misses = y->as_int();
    if (auto y = k.optional("speed_threshold_mps")) tp.speed_threshold_mps = y->as_double();
    if (auto y = k.optional("q_m2ps3")) tp.q_m2ps3 = y->as_double();
    if (auto y = k.optional("sigma_m")) tp.sigma_m = y->as_double();
    k.finish();
  }
  m.finish();
}

void read_evasion(const Value& v, EvasionParams& e) {
  StrictMap m = v.as_map();
  if (auto x = m.optional("t_cpa_threshold_s")) e.t_cpa_threshold_s = x->as_double();
  if (auto x = m.optional("safety_margin_m")) e.safety_margin_m = x->as_double();
  if (auto x = m.optional("candidate_step_deg")) e.candidate_step_rad = x->as_double() * kDeg;
  if (auto x = m.optional("evasion_speed_mps")) e.evasion_speed_mps = x->as_double();
  if (auto x = m.optional("evasion_duration_s")) e.evasion_duration_s = x->as_double();
  if (auto x = m.optional("sample_dt_s")) e.sample_dt_s = x->as_double();
  m.finish();
}

}  // namespace

GlobalPath load_path_file(const std::filesystem::path& file) {
  const std::string text = io::read_text_file(file);
  const std::string src = file.string();
  if (file.extension() == ".csv") {
    std::vector<Waypoint> w;
    std::istringstream in(text);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (line.empty() || line[0] == '#') continue;
      for (char& c : line)
        if (c == ',') c = ' ';
      std::istringstream ls(line);
      double a[7];
      for (double& x : a)
        if (!(ls >> x) || !std::isfinite(x)) throw ConfigError(src, n, "expected 7 finite numbers x,y,z,qw,qx,qy,qz");
      std::string extra;
      if (ls >> extra) throw ConfigError(src, n, "more than 7 values on the line");
      const Quat q(a[3], a[4], a[5], a[6]);
      if (std::abs(q.norm() - 1.0) > kQuatNormTolerance) throw ConfigError(src, n, "quaternion norm is not 1");
      w.push_back({Vec3(a[0], a[1], a[2]), q.normalized()});
    }
    if (w.empty()) throw ConfigError(src, 0, "no waypoints");
    return GlobalPath(std::move(w));
  }
  const Value root = io::detail::parse_document(text, src, "path_file");
  StrictMap m = root.as_map();
  std::vector<Waypoint> w;
  for (const auto& e : m.required("waypoints").as_seq()) w.push_back(read_waypoint(e));
  m.finish();
  if (w.empty()) root.fail("no waypoints");
  return GlobalPath(std::move(w));
}

void load_vehicle_simulation(const std::filesystem::path& file, VehicleSimParams& dyn, BodyGeometry& body) {
  const Value root = io::detail::parse_document(io::read_text_file(file), file.string(), "vehicle");
  StrictMap m = root.as_map();
  for (const char* k : {"name", "spheres", "inflation_m", "camera", "limits"}) m.ignore(k);
  if (auto s = m.optional("simulation")) {
    StrictMap d = s->as_map();
    if (auto x = d.optional("mass_kg")) dyn.body.mass_kg = x->as_double();
    if (auto x = d.optional("inertia_diag_kgm2")) dyn.body.inertia_kgm2 = x->as_vec3().asDiagonal();
    if (auto x = d.optional("linear_drag_N_per_mps")) dyn.body.linear_drag_N_per_mps = x->as_double();
    if (auto x = d.optional("angular_drag_Nm_per_radps")) dyn.body.angular_drag_Nm_per_radps = x->as_double();
    if (auto x = d.optional("physics_rate_hz")) dyn.physics_rate_hz = x->as_double();
    if (auto x = d.optional("controller_rate_hz")) dyn.controller.rate_hz = x->as_double();
    if (auto x = d.optional("actuator"))
      dyn.kind = x->as_one_of({"rotors", "box"}) == "box" ? ActuatorKind::BoxWrench : ActuatorKind::Rotors;
    if (auto x = d.optional("rotor_max_thrust_N"))
      for (auto& r : dyn.rotors) r.max_thrust_N = x->as_double();
    if (auto x = d.optional("rotor_time_constant_s"))
      for (auto& r : dyn.rotors) r.time_constant_s = x->as_double();
    d.finish();
  }
  std::vector<Vec3> axes;
  for (const auto& r : dyn.rotors) axes.push_back(r.thrust_dir_B);
  if (axes.size() == 8) body = BodyGeometry::omnicopter_default(axes);
  if (auto b = m.optional("body")) {
    body.parts.clear();
    for (const auto& e : b->as_seq()) {
      StrictMap p = e.as_map();
      BodyPrimitive prim;
      const std::string kind = p.required("kind").as_one_of({"box", "cylinder", "sphere"});
      prim.kind = kind == "box" ? BodyPrimitive::Box : kind == "cylinder" ? BodyPrimitive::Cylinder : BodyPrimitive::Sphere;
      prim.T_B_P = read_pose(p.required("pose"));
      if (auto x = p.optional("size")) prim.size_m = x->as_vec3();
      if (auto x = p.optional("radius_m")) prim.radius_m = x->as_double();
      if (auto x = p.optional("length_m")) prim.length_m = x->as_double();
      if (auto x = p.optional("name")) prim.name = x->as_string();
      p.finish();
      body.parts.push_back(prim);
    }
  }
  m.finish();
  io::detail::throw_if_problems(root, "vehicle simulation model", dyn.validate());
  io::detail::throw_if_problems(root, "vehicle body", body.validate());
}

ScenarioSpec parse_scenario_yaml(std::string_view text, std::string_view source, const std::filesystem::path& base) {
  const Value root = io::detail::parse_document(text, source, "scenario");
  StrictMap m = root.as_map();
  ScenarioSpec s;
  s.file = std::filesystem::path(std::string(source));
  if (auto x = m.optional("name")) s.name = x->as_string();
  if (auto x = m.optional("experiment")) s.experiment = x->as_string();
  if (auto x = m.optional("labels")) {
    StrictMap labels = x->as_map();  // a mapping without duplicate keys
    for (const auto& kv : x->node()) {
      const std::string key = kv.first.as<std::string>();
      s.labels[key] = labels.required(key).as_string();
    }
  }
  if (auto x = m.optional("seed")) s.seed = static_cast<std::uint64_t>(x->as_int64());
  const std::filesystem::path vehicle_file = resolve(base, m.required("vehicle"));
  s.vehicle = io::load_vehicle(vehicle_file);
  load_vehicle_simulation(vehicle_file, s.dynamics, s.body);
  if (auto x = m.optional("world")) read_world(*x, base, s.world);
  s.path = read_path(m.required("path"), base);
  if (auto x = m.optional("start")) s.start = read_pose(*x);
  if (auto x = m.optional("planner")) read_planner(*x, s.planner);
  if (auto x = m.optional("map")) {
    StrictMap p = x->as_map();
    if (auto k = p.optional("spacing_m")) s.map.spacing_m = k->as_double();
    if (auto k = p.optional("voxel_size_m")) s.map.voxel_size_m = k->as_double();
    if (auto k = p.optional("voxel_origin")) s.map.voxel_origin_W = k->as_vec3();
    if (auto k = p.optional("local_radius_m")) s.local_map.radius_m = k->as_double();
    if (auto k = p.optional("local_refresh_m")) s.local_map.refresh_distance_m = k->as_double();
    if (auto k = p.optional("cache")) s.map_cache = k->as_bool();
    if (auto k = p.optional("backend"))
      s.local_map.backend = k->as_one_of({"kdtree", "distance-field"}) == "kdtree" ? StaticBackend::KdTree : StaticBackend::DistanceField;
    if (auto k = p.optional("field_cell_m")) s.local_map.field_cell_m = k->as_double();
    if (auto k = p.optional("field_half_extent_m")) s.local_map.field_half_extent_m = k->as_double();
    if (auto k = p.optional("background")) s.local_map.background = k->as_bool();
    if (auto k = p.optional("background_slack_m")) s.local_map.background_slack_m = k->as_double();
    p.finish();
  }
  if (auto x = m.optional("simulation")) read_simulation(*x, s.sim);
  if (auto x = m.optional("perception")) read_perception(*x, s.perception);
  if (auto x = m.optional("threats")) read_threats(*x, s.threats);
  if (auto x = m.optional("evasion")) read_evasion(*x, s.evasion);
  if (auto x = m.optional("randomization")) {
    StrictMap p = x->as_map();
    if (auto k = p.optional("start_position_m")) s.randomization.start_position_m = k->as_vec3();
    if (auto k = p.optional("start_yaw_deg")) s.randomization.start_yaw_deg = k->as_double();
    if (auto k = p.optional("obstacle_position_m")) s.randomization.obstacle_position_m = k->as_vec3();
    p.finish();
  }
  m.finish();
  io::detail::throw_if_problems(root, "scenario", s.validate());
  return s;
}

ScenarioSpec load_scenario(const std::filesystem::path& file) {
  const std::string text = io::read_text_file(file);
  auto base = file.parent_path();
  if (base.empty()) base = ".";
  return parse_scenario_yaml(text, file.string(), base);
}

}  // namespace omnidwa::sim
