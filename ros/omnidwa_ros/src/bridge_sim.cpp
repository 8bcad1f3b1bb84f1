// SimBridge (bridge.hpp): sim::run_trial's closed loop without the planner, one physics step
// at a time, behind the C++17-clean header. C++20; the order of every draw and step is
// run_trial's, so a lockstep flight through ROS flies what `omnidwa run` flies.
#include "omnidwa_ros/bridge.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <random>
#include <stdexcept>

#include "omnidwa/io/map_cache.hpp"
#include "omnidwa/io/mesh_entry.hpp"
#include "omnidwa/io/mesh_io.hpp"
#include "omnidwa/sim/depth_camera.hpp"
#include "omnidwa/sim/ground_truth.hpp"
#include "omnidwa/sim/scenario_io.hpp"
#include "omnidwa/sim/vehicle_sim.hpp"
#include "omnidwa/sim/world.hpp"
#include "omnidwa/validation.hpp"

namespace omnidwa_ros {
namespace {
using omnidwa::Vec3;
Vec3d arr(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
QuatD quat(const omnidwa::Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }
}  // namespace

struct SimBridge::Impl {
  omnidwa::sim::ScenarioSpec spec;
  omnidwa::sim::World world;
  std::unique_ptr<omnidwa::sim::GroundTruthMonitor> truth;
  std::unique_ptr<omnidwa::sim::VehicleSimulator> vehicle;
  std::unique_ptr<omnidwa::sim::DepthCamera> camera;
  omnidwa::sim::DepthImage image;
  omnidwa::DepthFrame frame;
  omnidwa::Rng sensor_rng{1};
  std::deque<std::pair<std::int64_t, omnidwa::Twist>> pending;
  double dt = 0.0;
  std::int64_t step = 0, plan_every = 1, frame_every = 0, max_steps = 0;
  bool collided = false;
  std::string last_event;
  double clearance_since = 1e300;
  double distance = 0.0;
};

SimBridge::SimBridge(const std::string& file, const std::vector<std::string>& overrides, const std::string& cache_dir,
                     std::int64_t seed_in)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  try {
    m.spec = omnidwa::sim::load_scenario(file, overrides);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("scenario file: ") + e.what());
  }
  const omnidwa::sim::ScenarioSpec& spec = m.spec;
  const std::uint64_t seed = seed_in >= 0 ? static_cast<std::uint64_t>(seed_in) : spec.seed;
  (void)cache_dir;  // the simulator's world is the meshes themselves (no map build)
  for (const auto& e : spec.world.known_meshes) m.world.add_static_mesh(omnidwa::io::load_mesh_entry(e, omnidwa::io::mesh_plausibility(spec.map)), true);
  for (const auto& e : spec.world.unknown_meshes) m.world.add_static_mesh(omnidwa::io::load_mesh_entry(e, omnidwa::io::mesh_plausibility(spec.map)), false);
  for (const auto& b : spec.world.unknown_boxes) m.world.add_box(b.center_W, b.size_m, b.q_W, false);
  for (const auto& o : spec.world.moving) {
    if (o.kind == omnidwa::sim::MovingObstacleSpec::Sphere) m.world.add_moving_sphere(o.p0_W, o.v_W, o.radius_m, o.start_time_s);
    else m.world.add_moving_box(o.p0_W, o.v_W, o.size_m, omnidwa::Quat::Identity(), o.start_time_s);
  }
  m.truth = std::make_unique<omnidwa::sim::GroundTruthMonitor>(spec.body, m.world, spec.sim.ground_truth_cap_m,
                                                               spec.sim.ground_truth);
  m.vehicle = std::make_unique<omnidwa::sim::VehicleSimulator>(spec.dynamics);
  omnidwa::sim::RigidBodyState s0;
  const omnidwa::Waypoint& w0 = spec.path.waypoints().front();
  s0.T_W_B = spec.start ? *spec.start : omnidwa::Pose{w0.p_W, w0.q_W_B};
  m.vehicle->reset(s0);
  if (spec.perception.camera) m.camera = std::make_unique<omnidwa::sim::DepthCamera>(spec.perception.camera_params, m.world);
  m.dt = 1.0 / spec.dynamics.physics_rate_hz;
  m.plan_every = static_cast<std::int64_t>(std::llround(spec.planner.period_s / m.dt));
  m.frame_every = m.camera ? std::max<std::int64_t>(1, std::llround(1.0 / (spec.perception.camera_params.rate_hz * m.dt))) : 0;
  m.max_steps = static_cast<std::int64_t>(std::ceil(spec.sim.timeout_s / m.dt));
  m.sensor_rng = omnidwa::Rng(seed ^ 0x9E3779B97F4A7C15ull);
}

SimBridge::~SimBridge() = default;

double SimBridge::physics_dt_s() const { return impl_->dt; }
std::int64_t SimBridge::plan_every_steps() const { return impl_->plan_every; }
std::int64_t SimBridge::frame_every_steps() const { return impl_->frame_every; }
std::int64_t SimBridge::max_steps() const { return impl_->max_steps; }
double SimBridge::command_latency_s() const { return impl_->spec.sim.latency.fixed_s; }
std::int64_t SimBridge::step_index() const { return impl_->step; }
double SimBridge::time_s() const { return static_cast<double>(impl_->step) * impl_->dt; }

PoseD SimBridge::pose() const {
  const auto& s = impl_->vehicle->state();
  return {arr(s.T_W_B.p_W), quat(s.T_W_B.q_W_B)};
}
TwistD SimBridge::twist_B() const {
  const auto& s = impl_->vehicle->state();
  return {arr(s.v_B), arr(s.omega_B)};
}

bool SimBridge::set_command(const TwistD& c) {
  const omnidwa::Twist t{Vec3(c.v_B[0], c.v_B[1], c.v_B[2]), Vec3(c.omega_B[0], c.omega_B[1], c.omega_B[2])};
  if (!omnidwa::all_finite(t.v_B) || !omnidwa::all_finite(t.omega_B)) return false;
  Impl& m = *impl_;
  // run_trial's Fixed latency: the command of the cycle at step s applies from step
  // s + ceil(latency / dt) (0: this step, before it is integrated).
  m.pending.emplace_back(m.step + static_cast<std::int64_t>(std::ceil(m.spec.sim.latency.fixed_s / m.dt - 1e-9)), t);
  return true;
}

void SimBridge::advance() {
  Impl& m = *impl_;
  while (!m.pending.empty() && m.pending.front().first <= m.step) {
    m.vehicle->set_command(m.pending.front().second);
    m.pending.pop_front();
  }
  const Vec3 p_before = m.vehicle->state().T_W_B.p_W;
  m.vehicle->advance(m.dt);
  m.world.advance_to(static_cast<double>(m.step + 1) * m.dt);
  m.distance += (m.vehicle->state().T_W_B.p_W - p_before).norm();
  const omnidwa::sim::GroundTruthStep& gs = m.truth->update(m.vehicle->state().T_W_B);
  if (gs.exact) {
    m.clearance_since = std::min(m.clearance_since, gs.result.min_distance_m);
    if (gs.result.contact && !m.collided) {
      m.collided = true;
      m.last_event = "collision with object " + std::to_string(gs.result.closest_object_id) + " at t=" +
                     omnidwa::format_number(static_cast<double>(m.step + 1) * m.dt);
    }
  }
  ++m.step;
}

bool SimBridge::collided() const { return impl_->collided; }
std::string SimBridge::last_event() const { return impl_->last_event; }
double SimBridge::clearance_since_last_m() {
  Impl& m = *impl_;
  const double c = m.clearance_since > 1e299 ? m.spec.sim.ground_truth_cap_m : m.clearance_since;
  m.clearance_since = 1e300;
  m.truth->start_window();
  return c;
}
double SimBridge::min_clearance_m() const { return impl_->truth->min_m(); }
double SimBridge::distance_m() const { return impl_->distance; }

std::vector<Vec3d> SimBridge::capture_points_C() {
  Impl& m = *impl_;
  std::vector<Vec3d> out;
  if (!m.camera) return out;
  const auto& st = m.vehicle->state();
  const omnidwa::Pose T_W_C = st.T_W_B.compose(m.spec.vehicle.camera.T_B_C);
  m.camera->capture_depth_image(T_W_C, m.sensor_rng, m.image);
  omnidwa::sim::to_depth_frame(m.spec.perception.camera_params, m.image, T_W_C, m.frame);
  const omnidwa::Quat q_C_W = T_W_C.q_W_B.conjugate();
  out.reserve(m.frame.points_W.size());
  for (const auto& p : m.frame.points_W) out.push_back(arr(q_C_W * (p - T_W_C.p_W)));
  return out;
}

PoseD SimBridge::T_B_C() const {
  const auto& T = impl_->spec.vehicle.camera.T_B_C;
  return {arr(T.p_W), quat(T.q_W_B)};
}

bool SimBridge::threats_artificial() const {
  return impl_->spec.threats.source == omnidwa::sim::ThreatSpec::Artificial;
}

std::vector<ThreatD> SimBridge::artificial_threats() {
  Impl& m = *impl_;
  std::vector<ThreatD> out;
  if (!threats_artificial()) return out;
  // run_trial's artificial messages: ground truth latency_s ago, plus noise (same draws).
  const double t = time_s();
  std::normal_distribution<double> n01(0.0, 1.0);
  const double stamp = std::max(0.0, t - m.spec.threats.latency_s);
  auto noisy = [&](const Vec3& x, double sd) {
    return Vec3(x + sd * Vec3(n01(m.sensor_rng), n01(m.sensor_rng), n01(m.sensor_rng)));
  };
  for (const auto& o : m.world.moving_spheres()) {
    const Vec3 p = noisy(o.motion.position_at(stamp), m.spec.threats.position_noise_m);
    const Vec3 v = noisy(o.motion.velocity_at(stamp), m.spec.threats.velocity_noise_mps);
    out.push_back({o.id, stamp, arr(p), arr(v), o.radius_m});
  }
  for (const auto& o : m.world.moving_boxes()) {
    const Vec3 p = noisy(o.motion.position_at(stamp), m.spec.threats.position_noise_m);
    const Vec3 v = noisy(o.motion.velocity_at(stamp), m.spec.threats.velocity_noise_mps);
    out.push_back({o.id, stamp, arr(p), arr(v), 0.5 * o.size_m.norm()});
  }
  return out;
}

std::vector<PoseD> SimBridge::path() const {
  std::vector<PoseD> out;
  for (const auto& w : impl_->spec.path.waypoints()) out.push_back({arr(w.p_W), quat(w.q_W_B)});
  return out;
}

std::vector<MovingViz> SimBridge::moving_obstacles() const {
  std::vector<MovingViz> out;
  const double t = time_s();
  for (const auto& o : impl_->world.moving_spheres()) out.push_back({arr(o.motion.position_at(t)), o.radius_m, {}});
  for (const auto& o : impl_->world.moving_boxes()) out.push_back({arr(o.motion.position_at(t)), 0.0, arr(o.size_m)});
  return out;
}

std::vector<Vec3d> SimBridge::world_triangles_W(bool known) const {
  std::vector<Vec3d> out;
  const auto& files = known ? impl_->spec.world.known_meshes : impl_->spec.world.unknown_meshes;
  for (const auto& f : files) {
    const omnidwa::TriangleMesh mesh = omnidwa::io::load_mesh_entry(f);
    for (std::size_t i = 0; i < mesh.size(); ++i)
      for (const auto& v : mesh.triangle(i)) out.push_back(arr(v));
  }
  if (!known)
    for (const auto& b : impl_->spec.world.unknown_boxes) {
      // 12 triangles of the box
      const Vec3 h = 0.5 * b.size_m;
      auto corner = [&](int i) {
        return arr(b.center_W + b.q_W * Vec3((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z()));
      };
      static const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
      for (const auto& f : faces) {
        out.push_back(corner(f[0])); out.push_back(corner(f[1])); out.push_back(corner(f[2]));
        out.push_back(corner(f[0])); out.push_back(corner(f[2])); out.push_back(corner(f[3]));
      }
    }
  return out;
}

std::string SimBridge::scenario_name() const { return impl_->spec.name; }

}  // namespace omnidwa_ros
