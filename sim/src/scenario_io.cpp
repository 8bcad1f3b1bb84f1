#include "omnidwa/sim/scenario_io.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "omnidwa/io/config_yaml.hpp"
#include "omnidwa/io/mesh_budget.hpp"
#include "omnidwa/io/sdf_world.hpp"
#include "omnidwa/validation.hpp"
#include "omnidwa/io/vehicle_io.hpp"
#include "omnidwa/io/yaml_strict.hpp"
#include "omnidwa/io/yaml_util.hpp"
#include "omnidwa/path_generation.hpp"
#include "omnidwa/sim/profiles.hpp"
#include "omnidwa/sim/scenario_path.hpp"
#include "omnidwa/sim/scenario_settings.hpp"

namespace omnidwa::sim {
namespace {

using io::ConfigError;
using io::yaml::ConfigReader;
using io::yaml::StrictMap;
using io::yaml::Value;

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

// path.plan: converted only; sim::plan_scenario_path plans it (scenario_path.hpp).
PathPlanSpec read_path_plan(const Value& v) {
  StrictMap m = v.as_map();
  PathPlanSpec p;
  p.start = read_pose(m.required("start"));
  p.goal = read_pose(m.required("goal"));
  if (auto k = m.optional("planner")) p.planner = k->as_one_of({"rrtstar", "informed_rrtstar", "bitstar"});
  if (auto k = m.optional("time_s")) {
    p.time_s = k->as_double();
    if (!(p.time_s > 0)) k->fail("time_s must be > 0");
  }
  if (auto k = m.optional("iterations")) {
    p.iterations = k->as_int();
    if (p.iterations < 1) k->fail("iterations must be >= 1");
  }
  if (auto k = m.optional("margin_m")) {
    p.margin_m = k->as_double();
    if (!(p.margin_m > 0)) k->fail("margin_m must be > 0");
  }
  m.finish();
  return p;
}

GlobalPath read_path(const Value& v, const std::filesystem::path& base, std::optional<PathPlanSpec>* plan) {
  StrictMap m = v.as_map();
  const bool has_w = m.has("waypoints"), has_f = m.has("file"), has_s = m.has("spline"), has_p = m.has("plan");
  if (int(has_w) + int(has_f) + int(has_s) + int(has_p) != 1)
    v.fail("give exactly one of 'waypoints', 'file', 'spline' or 'plan'");
  GlobalPath path;
  try {
    if (has_p) {
      *plan = read_path_plan(m.required("plan"));
    } else if (has_w) {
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

// `pose: {position, rpy_deg | quaternion}` of a mesh entry (rpy: roll about x, pitch about y,
// yaw about z, applied in that order to the mesh: R = Rz(yaw) Ry(pitch) Rx(roll), as SDF and ROS).
Pose read_mesh_pose(const Value& v) {
  StrictMap m = v.as_map();
  Pose T;
  if (auto p = m.optional("position")) T.p_W = p->as_vec3();
  const bool rpy = m.has("rpy_deg"), quat = m.has("quaternion");
  if (rpy && quat) v.fail("give one of 'rpy_deg' or 'quaternion', not both");
  if (auto r = m.optional("rpy_deg")) {
    const Vec3 a = r->as_vec3() * kDeg;
    T.q_W_B = Quat(Eigen::AngleAxisd(a.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(a.y(), Vec3::UnitY()) *
                   Eigen::AngleAxisd(a.x(), Vec3::UnitX()));
  }
  if (auto q = m.optional("quaternion")) T.q_W_B = q->as_quat();
  m.finish();
  return T;
}

// A known/unknown mesh entry: `FILE` or `{file, pose, scale}` (scale: a number or [x, y, z]).
io::MeshEntry read_mesh_entry(const Value& v, const std::filesystem::path& base) {
  if (!v.is_map()) return io::MeshEntry(resolve(base, v));
  StrictMap m = v.as_map();
  io::MeshEntry e(resolve(base, m.required("file")));
  if (auto p = m.optional("pose")) e.T_W_M = read_mesh_pose(*p);
  if (auto k = m.optional("scale")) {
    e.scale = k->is_seq() ? k->as_vec3() : Vec3::Constant(k->as_double());
    if (!all_finite(e.scale) || (e.scale.array() == 0.0).any())
      k->fail("scale must be finite and non-zero (a number or [x, y, z]), got " + format_vec(e.scale));
  }
  m.finish();
  return e;
}

// `sdf: FILE` or `sdf: {file, model_paths, unknown_models, skip_models, plane_size_m, non_static,
// world, use_environment}`; read here so its errors carry the scenario's line.
void read_sdf(const Value& v, const std::filesystem::path& base, WorldSpec& w) {
  SdfSpec s;
  if (!v.is_map()) {
    s.file = resolve(base, v);
  } else {
    StrictMap m = v.as_map();
    s.file = resolve(base, m.required("file"));
    if (auto k = m.optional("model_paths"))
      for (const auto& e : k->as_seq()) s.options.model_paths.push_back(resolve(base, e));
    if (auto k = m.optional("unknown_models"))
      for (const auto& e : k->as_seq()) s.options.unknown_models.push_back(e.as_string());
    if (auto k = m.optional("skip_models"))
      for (const auto& e : k->as_seq()) s.options.skip_models.push_back(e.as_string());
    if (auto k = m.optional("plane_size_m")) {
      s.options.plane_size_m = k->as_double();
      if (!(std::isfinite(s.options.plane_size_m) && s.options.plane_size_m > 0)) k->fail("plane_size_m must be > 0");
    }
    if (auto k = m.optional("non_static")) {
      const std::string n = k->as_one_of({"known", "unknown", "skip"});
      s.options.non_static = n == "known"     ? io::SdfWorldOptions::NonStatic::Known
                             : n == "unknown" ? io::SdfWorldOptions::NonStatic::Unknown
                                              : io::SdfWorldOptions::NonStatic::Skip;
    }
    if (auto k = m.optional("world")) s.options.world_name = k->as_string();
    if (auto k = m.optional("use_environment")) s.options.use_environment = k->as_bool();
    m.finish();
  }
  try {
    io::SdfWorld sw = io::load_sdf_world(s.file, s.options);
    w.known_meshes.insert(w.known_meshes.end(), sw.known.begin(), sw.known.end());
    w.unknown_meshes.insert(w.unknown_meshes.end(), sw.unknown.begin(), sw.unknown.end());
  } catch (const std::exception& e) {
    v.fail(e.what());
  }
  w.sdf = std::move(s);
}

void read_world(const Value& v, const std::filesystem::path& base, WorldSpec& w) {
  StrictMap m = v.as_map();
  if (auto x = m.optional("known_meshes"))
    for (const auto& e : x->as_seq()) w.known_meshes.push_back(read_mesh_entry(e, base));
  if (auto x = m.optional("unknown_meshes"))
    for (const auto& e : x->as_seq()) w.unknown_meshes.push_back(read_mesh_entry(e, base));
  if (auto x = m.optional("sdf")) read_sdf(*x, base, w);
  // A mesh listed many times (same file, pose and scale) is one obstacle: read (and densified) once.
  w.known_meshes = io::unique_mesh_entries(w.known_meshes);
  w.unknown_meshes = io::unique_mesh_entries(w.unknown_meshes);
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
  const Value root = io::yaml::parse_document(text, src, "path_file");
  StrictMap m = root.as_map();
  std::vector<Waypoint> w;
  for (const auto& e : m.required("waypoints").as_seq()) w.push_back(read_waypoint(e));
  m.finish();
  if (w.empty()) root.fail("no waypoints");
  return GlobalPath(std::move(w));
}

VehicleModel load_vehicle_file(const std::filesystem::path& file, VehicleSimParams& dyn, BodyGeometry& body) {
  // io's vehicle reader reads the planner's model and checks the top-level keys; this reads
  // the simulator's sections of the same parse.
  return io::load_vehicle(file, [&](const Value& root, const Value* s, const Value* b) {
    if (s) {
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
    if (b) {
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
    io::yaml::throw_if_problems(root, "vehicle simulation model", dyn.validate());
    io::yaml::throw_if_problems(root, "vehicle body", body.validate());
  });
}

void load_vehicle_simulation(const std::filesystem::path& file, VehicleSimParams& dyn, BodyGeometry& body) {
  (void)load_vehicle_file(file, dyn, body);
}

ScenarioSpec parse_scenario_yaml(std::string_view text, std::string_view source, const std::filesystem::path& base,
                                 const std::vector<std::string>& overrides) {
  std::vector<io::yaml::Override> sets;
  for (const auto& o : overrides) sets.push_back(io::yaml::Override::parse(o));
  Value root = io::yaml::parse_document(text, source, "scenario", sets);
  ScenarioSpec s;
  // `profile:` (file or --set profile=NAME): its settings fill in what the file does not set.
  if (const YAML::Node pn = root.node()["profile"]; pn.IsDefined() && !pn.IsNull()) {
    const Value pv = StrictMap(root).required("profile");
    const std::string name = pv.as_string();
    const ScenarioProfile* profile = find_profile(name);
    if (!profile) pv.fail("unknown profile '" + name + "' (profiles: " + profile_names() + ")");
    std::vector<io::yaml::Override> settings;
    for (std::string_view kv : profile->settings) {
      io::yaml::Override o = io::yaml::Override::parse(kv);
      o.source = "profile " + name;
      settings.push_back(std::move(o));
    }
    io::yaml::fill_absent(root, settings);
    s.profile = name;
  }
  s.file = std::filesystem::path(std::string(source));
  ConfigReader r(root, "");
  describe(s, r);  // every described setting (scenario_settings.hpp); the custom keys below
  StrictMap& m = r.map();
  (void)m.optional("profile");  // applied above
  const std::filesystem::path vehicle_file = resolve(base, m.required("vehicle"));
  s.vehicle = load_vehicle_file(vehicle_file, s.dynamics, s.body);
  s.vehicle_file = vehicle_file;
  if (auto x = m.optional("world")) read_world(*x, base, s.world);
  s.path = read_path(m.required("path"), base, &s.path_plan);
  if (auto x = m.optional("start")) s.start = read_pose(*x);
  r.finish();
  io::yaml::throw_if_problems(root, "scenario", s.validate());
  return s;
}

ScenarioSpec load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  const std::string text = io::read_text_file(file);
  auto base = file.parent_path();
  if (base.empty()) base = ".";
  ScenarioSpec s = parse_scenario_yaml(text, file.string(), base, overrides);
  if (s.path_plan) plan_scenario_path(s);  // issue 14: the reader only converted path.plan
  return s;
}

}  // namespace omnidwa::sim
