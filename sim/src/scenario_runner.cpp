#include "omnidwa/sim/scenario_runner.hpp"
#include "omnidwa/validation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

#include "omnidwa/autonomy_stack.hpp"
#include "omnidwa/global/detour_planner.hpp"
#include "omnidwa/io/log_schema.hpp"
#include "omnidwa/io/mesh_io.hpp"
#include "omnidwa/local_map.hpp"
#include "omnidwa/sim/depth_camera.hpp"
#include "omnidwa/sim/faults.hpp"
#include "omnidwa/sim/ground_truth.hpp"
#include "omnidwa/sim/vehicle_sim.hpp"
#include "omnidwa/sim/world.hpp"

namespace omnidwa::sim {

io::Json labels_json(const std::map<std::string, std::string>& labels) {
  io::Json j;
  for (const auto& [k, v] : labels) j.set(k, v);
  return j;
}

AutonomyStackConfig autonomy_stack_config(const ScenarioSpec& spec) {
  AutonomyStackConfig stack_cfg;
  stack_cfg.vehicle = spec.vehicle;
  stack_cfg.planner = spec.planner;
  stack_cfg.evasion = spec.evasion;
  stack_cfg.supervisor = spec.supervisor;
  stack_cfg.facing = spec.facing;
  stack_cfg.observed = spec.perception.observed;
  stack_cfg.unknown_obstacles = spec.perception.camera;
  stack_cfg.unknown = spec.perception.unknown;
  stack_cfg.threat_source = spec.threats.source == ThreatSpec::Artificial ? ThreatSource::Artificial
                            : spec.threats.source == ThreatSpec::Tracker  ? ThreatSource::Tracker
                                                                          : ThreatSource::None;
  stack_cfg.cluster_tolerance_m = spec.threats.cluster_tolerance_m;
  stack_cfg.cluster_min_points = spec.threats.cluster_min_points;
  stack_cfg.tracker = spec.threats.tracker;
  stack_cfg.recovery = spec.recovery;
  stack_cfg.prediction = spec.robustness;  // issue 15: the known latency is the fixed one
  stack_cfg.prediction.latency_s = spec.sim.latency.mode == LatencySpec::Fixed ? spec.sim.latency.fixed_s : 0.0;
  return stack_cfg;
}

io::Json summary_json(const TrialResult& r) {
  io::Json j;
  const TrialMetrics& m = r.metrics;
  j.set("outcome", to_string(r.outcome));
  j.set("collisions", r.collisions);
  j.set("cross_track_mean_m", m.cross_track_mean_m);
  j.set("cross_track_max_m", m.cross_track_max_m);
  j.set("heading_error_mean_deg", m.heading_error_mean_deg);
  j.set("lookahead_error_mean_deg", m.lookahead_error_mean_deg);
  j.set("distance_m", m.distance_m);
  j.set("flight_time_s", m.flight_time_s);
  j.set("min_clearance_m", m.min_clearance_m);
  j.set("planning_time_ms.mean", m.planning_time_mean_ms);
  j.set("planning_time_ms.p50", m.planning_time_p50_ms);
  j.set("planning_time_ms.p99", m.planning_time_p99_ms);
  j.set("planning_time_ms.max", m.planning_time_max_ms);
  j.set("planning_cycles", m.planning_cycles);
  j.set("wall_time_s", r.wall_time_s);
  j.set("realtime_factor", r.wall_time_s > 0 ? m.flight_time_s / r.wall_time_s : 0.0);
  j.set("seed", static_cast<std::int64_t>(r.seed));
  j.set("scenario", r.scenario);
  j.set("experiment", r.experiment);
  j.set("labels", labels_json(r.labels));
  j.set("static_points", r.static_points);
  io::Json ev = io::Json::array();
  for (const auto& e : r.events) ev.push(io::Json().set("t", e.time_s).set("what", e.what));
  j.set("events", ev);
  if (r.has_stop) j.set("stop", io::blockage_json(r.stop));
  return j;
}

namespace {
// log.unknown_sample: every ceil(|O_u| / max)-th voxel centre of O_u (at most `max`).
void sample_unknown(const std::vector<Vec3>& points, int max, CycleRecord& cycle) {
  const std::size_t m = static_cast<std::size_t>(max);
  const std::size_t stride = std::max<std::size_t>(1, (points.size() + m - 1) / m);
  cycle.unknown_sample_stride = stride;
  cycle.unknown_sample_W.clear();
  for (std::size_t i = 0; i < points.size(); i += stride) cycle.unknown_sample_W.push_back(points[i]);
}
}  // namespace

TrialResult run_trial(const ScenarioSpec& spec, std::uint64_t seed, const TrialOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  throw_if_invalid(spec.validate(), "scenario '" + spec.name + "'");
  TrialResult res;
  res.seed = seed;
  res.scenario = spec.name;
  res.experiment = spec.experiment;
  res.labels = spec.labels;

  // ---- world (truth) and the planner's static map (the known meshes only)
  World world;
  const io::MeshPlausibility plausible = io::mesh_plausibility(spec.map);  // before any densification
  for (const auto& e : spec.world.known_meshes) world.add_static_mesh(io::load_mesh_entry(e, plausible), true);
  for (const auto& e : spec.world.unknown_meshes) world.add_static_mesh(io::load_mesh_entry(e, plausible), false);
  for (const auto& b : spec.world.unknown_boxes) world.add_box(b.center_W, b.size_m, b.q_W, false);
  for (const auto& m : spec.world.moving) {
    if (m.kind == MovingObstacleSpec::Sphere) world.add_moving_sphere(m.p0_W, m.v_W, m.radius_m, m.start_time_s);
    else world.add_moving_box(m.p0_W, m.v_W, m.size_m, Quat::Identity(), m.start_time_s);
  }
  std::vector<Vec3> static_points;
  if (!spec.world.known_meshes.empty()) {
    io::MapCacheOptions cache{opt.cache_dir, spec.map_cache && !opt.cache_dir.empty()};
    static_points = io::build_static_map_entries(spec.world.known_meshes, spec.map, cache);
  }
  res.static_points = static_points.size();
  if (opt.on_static_map) opt.on_static_map(static_points);
  LocalMap local_map(std::move(static_points), spec.local_map);

  // The robot's pipeline (O_u, clusters, tracker, supervisor with planner and evasion).
  AutonomyStack stack(autonomy_stack_config(spec), local_map, seed);
  // Stall recovery (issue 14): the OMPL detour planner, seeded per trial.
  global::GlobalPlannerParams detour_params;
  detour_params.seed = seed;
  global::DetourPlanner detours(spec.vehicle, detour_params);
  if (spec.recovery.enabled) stack.set_path_recovery(&detours);
  throw_if_invalid(stack.supervisor().problems(), "scenario '" + spec.name + "' planner");
  stack.set_path(spec.path);
  // Ground truth at every physics step; the exact FCL check runs only when the conservative
  // bound cannot rule out a contact or a new per-cycle minimum (simulation.ground_truth_skip).
  GroundTruthMonitor truth(spec.body, world, spec.sim.ground_truth_cap_m, spec.sim.ground_truth);

  VehicleSimulator vehicle(spec.dynamics);
  RigidBodyState s0;
  const Waypoint& w0 = spec.path.waypoints().front();
  s0.T_W_B = spec.start ? *spec.start : Pose{w0.p_W, w0.q_W_B};
  vehicle.reset(s0);

  // Perception: the depth camera's frames go to the stack (O_u, and clusters for the tracker).
  // A frame is the depth image (for O_u's raycast memory, the threat memory's "seen gone" test
  // and the braking rule's observed space) and its points (bit for bit those of capture()).
  std::unique_ptr<DepthCamera> camera;
  DepthImage image;
  DepthFrame frame;
  if (spec.perception.camera) camera = std::make_unique<DepthCamera>(spec.perception.camera_params, world);

  std::unique_ptr<io::JsonLinesWriter> log;
  if (!opt.out_dir.empty()) {
    std::filesystem::create_directories(opt.out_dir);
    log = std::make_unique<io::JsonLinesWriter>(opt.out_dir / "log.jsonl");
  }

  // ---- fixed-step loop on integer step counts (no drift): physics every step, planning
  // every `plan_every` steps, camera frames every `frame_every`, commands applied `latency`
  // after the state they came from.
  const double dt = 1.0 / spec.dynamics.physics_rate_hz;
  const auto plan_every = static_cast<std::int64_t>(std::llround(spec.planner.period_s / dt));
  const auto frame_every = std::max<std::int64_t>(1, std::llround(1.0 / (spec.perception.camera_params.rate_hz * dt)));
  const auto max_steps = static_cast<std::int64_t>(std::ceil(spec.sim.timeout_s / dt));
  Rng sensor_rng(seed ^ 0x9E3779B97F4A7C15ull);
  MetricsAccumulator metrics;
  std::deque<std::pair<std::int64_t, Twist>> pending;
  // ---- injected faults (issue 15, faults.hpp): all off = the loop above, bit for bit.
  FaultInjector faults(spec.faults, seed);
  struct LateFrame {
    std::int64_t step;
    double t;
    DepthFrame frame;
  };
  std::deque<LateFrame> late_frames;  // faults.camera.delay_s
  const auto frame_delay_steps = static_cast<std::int64_t>(std::llround(spec.faults.camera.delay_s / dt));
  VehicleState odometry{s0.T_W_B, Twist{s0.v_B, s0.omega_B}};  // the planner's newest odometry
  double odometry_t = 0.0;
  struct Command {
    std::int64_t step;
    std::int64_t seq;
    Twist command;
  };
  std::deque<Command> spiked;  // faults.latency: commands by the step they take effect
  std::int64_t command_seq = 0, applied_seq = -1;
  bool rotor_lost = false;
  std::optional<RotorFaultResponse> fault_tolerant;  // a detected rotor loss: hold a hover-capable attitude
  GlobalPath fault_path;  // the path re-expressed for it (faults.rotor.planner_reference)
  Twist in_effect = vehicle.command();
  std::vector<ThreatMessage> threats;
  double clearance_since_cycle = 1e300;
  const Vec3 camera_axis_B = spec.vehicle.camera.optical_axis_B();
  bool done = false;
  std::int64_t step = 0;
  for (; step <= max_steps && !done; ++step) {
    const double t = step * dt;
    const RigidBodyState& st = vehicle.state();
    if (camera && step % frame_every == 0) {
      const Pose T_W_C = st.T_W_B.compose(spec.vehicle.camera.T_B_C);
      camera->capture_depth_image(T_W_C, sensor_rng, image);
      to_depth_frame(spec.perception.camera_params, image, T_W_C, frame);
      if (!faults.drop_frame()) {
        if (frame_delay_steps > 0) late_frames.push_back({step + frame_delay_steps, t, frame});
        else stack.on_depth_frame(t, frame);
      }
    }
    while (!late_frames.empty() && late_frames.front().step <= step) {  // stamped at capture
      stack.on_depth_frame(late_frames.front().t, late_frames.front().frame);
      late_frames.pop_front();
    }
    if (step % plan_every == 0) {
      const VehicleState vs{st.T_W_B, Twist{st.v_B, st.omega_B}};
      if (spec.threats.source == ThreatSpec::Artificial) {
        // The paper's artificial messages: ground truth `latency_s` ago, plus noise.
        threats.clear();
        std::normal_distribution<double> n01(0.0, 1.0);
        const double stamp = std::max(0.0, t - spec.threats.latency_s);
        auto noisy = [&](const Vec3& x, double sd) { return Vec3(x + sd * Vec3(n01(sensor_rng), n01(sensor_rng), n01(sensor_rng))); };
        for (const auto& m : world.moving_spheres())
          threats.push_back({noisy(m.motion.position_at(stamp), spec.threats.position_noise_m),
                             noisy(m.motion.velocity_at(stamp), spec.threats.velocity_noise_mps), stamp, m.radius_m,
                             Mat6::Zero(), m.id});
        for (const auto& m : world.moving_boxes())
          threats.push_back({noisy(m.motion.position_at(stamp), spec.threats.position_noise_m),
                             noisy(m.motion.velocity_at(stamp), spec.threats.velocity_noise_mps), stamp, 0.5 * m.size_m.norm(),
                             Mat6::Zero(), m.id});
        stack.on_threats(threats);
      }
      if (spec.faults.odometry.active()) {
        if (faults.odometry(t, vs, odometry)) odometry_t = t;  // else a dropout: the last one stays
      } else {
        odometry = vs, odometry_t = t;
      }
      CycleRecord& cycle = stack.plan(t, odometry, odometry_t);
      const SupervisorOutput& out = cycle.out;
      const double compute_s = cycle.planning_time_s;
      const PlanResult& plan = out.plan;
      metrics.add_planning_time(compute_s);
      const double latency = spec.sim.latency.mode == LatencySpec::Fixed ? spec.sim.latency.fixed_s : compute_s;
      if (spec.faults.latency.active()) {  // spikes: ordered by the step they take effect
        const double late = latency + faults.latency_spike_s();
        const Command c{step + static_cast<std::int64_t>(std::ceil(late / dt - 1e-9)), command_seq++, out.command};
        auto at = spiked.end();
        while (at != spiked.begin() && std::prev(at)->step > c.step) --at;
        spiked.insert(at, c);
      } else {
        pending.emplace_back(step + static_cast<std::int64_t>(std::ceil(latency / dt - 1e-9)), out.command);
      }
      const Planner& planner = stack.supervisor().planner();
      const Vec3 p_look = planner.tracker().path() ? planner.tracker().lookahead_point() : st.T_W_B.p_W;
      metrics.add_sample(spec.path, st.T_W_B, st.T_W_B.q_W_B * camera_axis_B, p_look);
      if (opt.keep_trajectory) {
        res.trajectory.push_back(st.T_W_B);
        res.trajectory_time_s.push_back(t);
        res.trajectory_mode.push_back(out.mode);
      }
      for (const auto& tr : out.transitions_this_step) res.events.push_back({tr.time_s, io::transition_text(tr)});
      if (log) {
        // What only the simulator knows goes into the record too.
        cycle.cross_track_m = distance_to_path(spec.path, st.T_W_B.p_W);
        cycle.clearance_m = clearance_since_cycle > 1e299 ? spec.sim.ground_truth_cap_m : clearance_since_cycle;
        if (spec.log.rollouts > 0) {  // the DWA's rollouts, when it ran this cycle
          if (out.planned) planner.log_rollouts(static_cast<std::size_t>(spec.log.rollouts), cycle.rollouts);
          else cycle.rollouts.clear();
        }
        if (spec.log.unknown_sample > 0) sample_unknown(stack.unknown_obstacles().points(), spec.log.unknown_sample, cycle);
        if (spec.log.threats) {  // what the threat source gave the stack this cycle
          cycle.threat_messages_logged = true;
          if (spec.threats.source == ThreatSpec::Artificial) cycle.threat_messages = threats;
          else if (spec.threats.source == ThreatSpec::Tracker) cycle.threat_messages = stack.tracker().threats(t);
          else cycle.threat_messages.clear();
        }
        io::write_cycle(*log, cycle);
      }
      clearance_since_cycle = 1e300;
      truth.start_window();  // the tolerance on clearance_m holds per cycle (and so overall)
      if (opt.on_cycle)
        opt.on_cycle({t, out.planned ? plan.progress_m : 0.0, spec.path.length(), out.planned ? plan.status : PlanStatus::Ok,
                      out.mode, compute_s * 1e3});
      if (out.state == SupervisorState::GoalReached) {
        res.outcome = Outcome::Success;
        res.events.push_back({t, "goal reached"});
        break;
      }
      if (out.state == SupervisorState::Stalled)  // issue 17: say why it stopped
        for (const auto& tr : out.transitions_this_step)
          if (tr.has_blockage) res.has_stop = true, res.stop = tr.blockage;
      if (out.state == SupervisorState::Stalled && stack.recovery().blocked()) {  // issue 14
        res.outcome = Outcome::Blocked;
        res.events.push_back({t, stack.recovery().blocked_reason()});
        break;
      }
      if (out.state == SupervisorState::Stalled) {
        res.outcome = Outcome::Stalled;
        res.events.push_back({t, "stalled: no progress for " + std::to_string(spec.supervisor.stall_time_s) + " s"});
        break;
      }
      if (out.planned && plan.status == PlanStatus::InvalidInput)
        throw std::runtime_error("planner rejected its input: " + plan.message);
    }
    while (!pending.empty() && pending.front().first <= step) {
      vehicle.set_command(pending.front().second);
      in_effect = pending.front().second;
      pending.pop_front();
    }
    while (!spiked.empty() && spiked.front().step <= step) {
      if (spiked.front().seq > applied_seq) {  // a command older than the one in effect is discarded
        vehicle.set_command(spiked.front().command);
        in_effect = spiked.front().command;
        applied_seq = spiked.front().seq;
      }
      spiked.pop_front();
    }
    if (spec.faults.gusts.active()) vehicle.set_disturbance(faults.disturbance(t));
    if (spec.faults.rotor.active() && !rotor_lost && t >= spec.faults.rotor.time_s) {
      rotor_lost = true;
      if (!vehicle.fail_rotor(spec.faults.rotor.rotor, spec.faults.rotor.detected))
        throw std::runtime_error("faults.rotor.index " + std::to_string(spec.faults.rotor.rotor) + ": the vehicle has no such rotor");
      std::string what = "rotor " + std::to_string(spec.faults.rotor.rotor) + " lost (" +
                         (spec.faults.rotor.detected ? "detected: the allocation redistributes" : "undetected") + ")";
      const RotorFaultSpec& rf = spec.faults.rotor;
      fault_tolerant = RotorFaultResponse::engage(vehicle, rf, spec.perception.camera ? &camera_axis_B : nullptr);
      if (fault_tolerant) {
        const auto& rotors = dynamic_cast<const RotorActuator&>(vehicle.actuator());
        const Vec3& up_B = fault_tolerant->up_B();
        Wrench hover;
        hover.force_B = spec.dynamics.body.mass_kg * spec.dynamics.body.gravity_mps2 * up_B;
        what += "; holding world up at " + format_vec(up_B) + " in B (" +
                format_number(std::acos(std::clamp(up_B.z(), -1.0, 1.0)) * 180.0 / kPi) + " deg tilt, wrench margin " +
                format_number(wrench_margin(rotors.allocator(), hover)) + " N)";
        if (rf.planner_reference) {  // the planner plans for that attitude (issue 15)
          stack.set_tilt_reference_B(up_B);
          fault_path = reexpress_path(spec.path, up_B);
          stack.set_path(fault_path);
          what += "; planner: tilt envelope and path orientations from it";
        }
      }
      res.events.push_back({t, what});
    }
    if (fault_tolerant) vehicle.set_command(fault_tolerant->command(in_effect, vehicle.state()));
    const Vec3 p_before = vehicle.state().T_W_B.p_W;
    vehicle.advance(dt);
    world.advance_to((step + 1) * dt);
    metrics.add_distance((vehicle.state().T_W_B.p_W - p_before).norm());
    // A skipped step has clearance provably > contact band and >= the cycle's minimum minus
    // the tolerance: it can neither be a contact nor lower the metrics beyond the tolerance.
    const GroundTruthStep& gs = truth.update(vehicle.state().T_W_B);
    if (gs.exact) {
      const GroundTruthResult& g = gs.result;
      metrics.add_clearance(g.min_distance_m);
      clearance_since_cycle = std::min(clearance_since_cycle, g.min_distance_m);
      if (g.contact) {
        res.outcome = Outcome::Collision;
        res.collisions = 1;
        res.events.push_back({(step + 1) * dt, "collision with object " + std::to_string(g.closest_object_id)});
        done = true;
      }
    }
  }
  if (!done && res.outcome != Outcome::Success && res.outcome != Outcome::Stalled && res.outcome != Outcome::Blocked) {
    res.outcome = Outcome::Timeout;
    res.events.push_back({spec.sim.timeout_s, "timeout"});
  }
  res.metrics = metrics.finish(vehicle.time_s());
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!opt.out_dir.empty()) io::write_text_file(opt.out_dir / "summary.json", summary_json(res).dump(2) + "\n");
  return res;
}

}  // namespace omnidwa::sim
