#pragma once
// The descriptions (omnidwa/config/setting.hpp) of a scenario file's settings: every key of
// docs/scenarios.md's reference table comes from here and from the core structs' descriptions
// (config/planner_settings.hpp, config/reactive_settings.hpp, io/map_settings.hpp). The keys
// marked custom (vehicle, world, path, start) are read by hand in scenario_io.cpp.
#include "omnidwa/config/planner_settings.hpp"
#include "omnidwa/config/reactive_settings.hpp"
#include "omnidwa/config/recovery_settings.hpp"
#include "omnidwa/config/stack_settings.hpp"
#include "omnidwa/io/map_settings.hpp"
#include "omnidwa/sim/scenario.hpp"

namespace omnidwa::sim {

template <class V>
void describe(DepthCameraParams& c, V& v) {
  using config::Range;
  v.integer("width_px", c.width_px, Range::in(1, 16384), "px", "image width");
  v.integer("height_px", c.height_px, Range::in(1, 16384), "px", "image height");
  v.number("horizontal_fov_deg", c.horizontal_fov_deg, Range{0.0, 180.0, true, true}, "deg", "horizontal field of view");
  v.number("min_range_m", c.min_range_m, Range::positive_at_most(1e3), "m", "nearest depth (along the optical axis)");
  v.number("max_range_m", c.max_range_m, Range::positive_at_most(1e3), "m", "farthest depth (> min_range_m)");
  v.number("rate_hz", c.rate_hz, Range::in(0.1, 1000.0), "Hz", "frame rate");
  v.number("noise_stddev_m", c.noise_stddev_m, Range::non_negative(), "m", "constant part of the depth noise std dev");
  v.number("noise_per_m2", c.noise_per_m2, Range::non_negative(), "1/m", "depth^2 part: sigma += noise_per_m2 * z^2");
  v.integer("pixel_stride", c.pixel_stride, Range::in(1, 16384), "", "cast every stride-th column and row");
}

template <class V>
void describe(SimulationSpec& s, V& v) {
  using config::Range;
  v.number("timeout_s", s.timeout_s, Range::positive_at_most(1e5), "s", "simulated time limit -> Timeout");
  v.number("ground_truth_cap_m", s.ground_truth_cap_m, Range::positive(), "m", "clearance above this is reported as this");
  v.flag("ground_truth_skip", s.ground_truth.enabled, "skip exact ground-truth checks where a bound proves clearance (same contacts)");
  v.number("ground_truth_tolerance_m", s.ground_truth.tolerance_m, Range::non_negative(), "m",
           "absolute part of the reported min-clearance tolerance");
  v.number("ground_truth_tolerance_fraction", s.ground_truth.tolerance_fraction, Range{0.0, 1.0, false, true}, "",
           "relative part of the min-clearance tolerance");
  v.number("ground_truth_contact_band_m", s.ground_truth.contact_band_m, Range::positive(), "m", "exact check whenever the bound is below this");
  v.number("ground_truth_max_interval_s", s.ground_truth.max_interval_s, Range::positive_at_most(1e5), "s", "exact check at least this often");
  v.section("latency", "when a command takes effect", [&](auto& l) {
    l.choice("mode", s.latency.mode, {{"fixed", LatencySpec::Fixed}, {"measured", LatencySpec::Measured}},
             "fixed: from t + fixed_s; measured: from t + the measured planning time");
    l.number("fixed_s", s.latency.fixed_s, Range::in(0.0, 10.0), "s", "fixed: the command computed at t applies from t + this");
  });
}

template <class V>
void describe(PerceptionSpec& p, V& v) {
  v.flag("camera", p.camera, "simulate the depth camera and build O_u from it");
  v.flag("blind", p.blind,
         "fly blind on purpose: allow unknown obstacles without the camera, and moving obstacles without the camera and a "
         "threat source (else an error); not with camera");
  v.group("camera_params", p.camera_params, "the depth camera (DepthCameraParams)");
  v.group("unknown", p.unknown, "the unknown-obstacle set O_u (UnknownObstacleParams)");
  v.group("observed", p.observed, "recent depth frames for planner.braking_rule (ObservedSpaceParams)");
}

template <class V>
void describe(ThreatSpec& t, V& v) {
  using config::Range;
  v.choice("source", t.source, {{"none", ThreatSpec::None}, {"artificial", ThreatSpec::Artificial}, {"tracker", ThreatSpec::Tracker}},
           "threat messages: none, artificial (ground truth, the paper's) or tracker (needs perception.camera)");
  v.number("latency_s", t.latency_s, Range::in(0.0, 10.0), "s", "artificial: the message describes the state this long ago");
  v.number("position_noise_m", t.position_noise_m, Range::non_negative(), "m", "artificial: Gaussian noise std dev per axis");
  v.number("velocity_noise_mps", t.velocity_noise_mps, Range::non_negative(), "m/s", "artificial: Gaussian velocity noise std dev");
  v.number("cluster_tolerance_m", t.cluster_tolerance_m, Range::positive(), "m", "tracker: Euclidean clustering distance");
  v.integer("cluster_min_points", t.cluster_min_points, Range::in(1, 1e7), "", "tracker: smallest cluster");
  v.group("tracker", t.tracker, "the constant-velocity Kalman tracker (ThreatTrackerParams)");
}

template <class V>
void describe(LogSpec& l, V& v) {
  using config::Range;
  v.integer("rollouts", l.rollouts, Range::in(0, 1000), "",
            "K: per planning cycle, log the chosen rollout, the K best others (J, per-term costs, poses) and up to K "
            "rejected ones (reason); 0 = none (the command is the same either way)");
  v.integer("unknown_sample", l.unknown_sample, Range::in(0, 1000000), "",
            "per planning cycle, log at most this many O_u voxel centres (an even subsample); 0 = none");
  v.flag("threats", l.threats,
         "per planning cycle, log the threat messages of threats.source (artificial: the messages; tracker: its tracks)");
}

template <class V>
void describe(RandomizationSpec& r, V& v) {
  v.vec3("start_position_m", r.start_position_m, config::Range::in(0.0, 1e3), "m", "uniform jitter half-width of the start position per axis");
  v.number("start_yaw_deg", r.start_yaw_deg, config::Range::in(0.0, 180.0), "deg", "uniform jitter half-width of the start yaw");
  v.vec3("obstacle_position_m", r.obstacle_position_m, config::Range::in(0.0, 1e3), "m", "jitter of unknown boxes and moving obstacles");
}

template <class V>
void describe(FaultSpec& f, V& v) {
  using config::Range;
  v.section("odometry", "the planner's odometry (the flight controller's state stays true)", [&](auto& o) {
    o.number("position_noise_m", f.odometry.position_noise_m, Range::in(0.0, 10.0), "m", "Gaussian noise std dev per world axis");
    o.number("attitude_noise_deg", f.odometry.attitude_noise_deg, Range::in(0.0, 90.0), "deg",
             "std dev of a small rotation per body axis");
    o.number("velocity_noise_mps", f.odometry.velocity_noise_mps, Range::in(0.0, 10.0), "m/s",
             "Gaussian noise std dev per body axis of the linear velocity");
    o.vec3("position_bias_m", f.odometry.position_bias_m, Range::in(-10.0, 10.0), "m", "constant offset in W");
    o.vec3("attitude_bias_deg", f.odometry.attitude_bias_deg, Range::in(-90.0, 90.0), "deg",
           "constant rotation vector in B (roll, pitch, yaw)");
    o.vec3("velocity_bias_mps", f.odometry.velocity_bias_mps, Range::in(-10.0, 10.0), "m/s", "constant offset in B");
    o.number("dropout_probability", f.odometry.dropout_probability, Range::in(0.0, 1.0), "",
             "per planning cycle: the chance that a dropout (no odometry) starts");
    o.number("dropout_duration_s", f.odometry.dropout_duration_s, Range::positive_at_most(1e3), "s", "length of a dropout");
  });
  v.section("camera", "depth frames lost or late (depth noise: perception.camera_params)", [&](auto& c) {
    c.number("drop_fraction", f.camera.drop_fraction, Range::in(0.0, 1.0), "", "chance that a depth frame is lost");
    c.number("delay_s", f.camera.delay_s, Range::in(0.0, 10.0), "s", "every kept frame arrives this long after its capture");
  });
  v.section("latency", "latency spikes on top of simulation.latency", [&](auto& l) {
    l.number("spike_probability", f.latency.spike_probability, Range::in(0.0, 1.0), "", "per command: the chance of a spike");
    l.number("spike_s", f.latency.spike_s, Range::in(0.0, 10.0), "s", "extra latency of a spiked command");
  });
  v.section("gusts", "wind gusts: a disturbance on the rigid body (linear drag on the air velocity + quadratic drag)", [&](auto& g) {
    g.number("speed_mps", f.gusts.speed_mps, Range::in(0.0, 50.0), "m/s", "peak air speed of a gust (horizontal, random direction)");
    g.number("duration_s", f.gusts.duration_s, Range::in(0.01, 1e3), "s", "length of a gust (1 - cos profile)");
    g.number("rate_hz", f.gusts.rate_hz, Range::in(0.0, 100.0), "Hz", "mean gust onsets per second after the previous gust ends");
    g.number("drag_N_per_mps2", f.gusts.drag_N_per_mps2, Range::in(0.0, 100.0), "N/(m/s)^2",
             "quadratic drag 0.5 rho C_d A: force = this * |w| * w");
  });
  v.section("rotor", "loss of one rotor", [&](auto& r) {
    r.integer("index", f.rotor.rotor, Range::in(-1, 11), "", "0-based rotor that stops at time_s; -1 = none");
    r.number("time_s", f.rotor.time_s, Range::in(0.0, 1e5), "s", "when it stops");
    r.flag("detected", f.rotor.detected, "the allocation knows and redistributes to the other rotors (else it keeps commanding it)");
    r.choice("attitude", f.rotor.attitude,
             {{"max_margin", FaultTolerantAttitude::MaxMargin}, {"min_tilt", FaultTolerantAttitude::MinTilt},
              {"none", FaultTolerantAttitude::None}},
             "detected: the attitude the fault-tolerant mode holds: max_margin (largest wrench margin around hover), "
             "min_tilt (smallest tilt with 1.1 x the weight; round 2), none (no fault-tolerant mode)");
    r.number("turn_rate_deg_s", f.rotor.turn_rate_deg_s, Range::in(0.0, 720.0), "deg/s",
             "rate limit of the turn to that attitude; 0 = none (a proportional turn, round 2)");
    r.number("turn_accel_radps2", f.rotor.turn_accel_radps2, Range::in(0.0, 1000.0), "rad/s^2",
             "from the loss on, the velocity controller's angular acceleration bound; 0 = unchanged (7)");
    r.number("turn_rate_gain_per_s", f.rotor.turn_rate_gain_per_s, Range::in(0.0, 1000.0), "1/s",
             "from the loss on, the velocity controller's angular rate gain; 0 = unchanged (7)");
    r.number("vertical_priority", f.rotor.vertical_priority, Range::in(1.0, 1000.0), "",
             "after the loss the allocation weighs world-up force this many times the other force axes; 1 = none");
    r.number("torque_priority", f.rotor.torque_priority, Range::in(0.001, 1e6), "",
             "after the loss the allocation weighs torque this many times force (round 2: 3)");
    r.flag("hold_while_turning", f.rotor.hold_while_turning,
           "hold the height (climb back, never descend) and ignore the planner until the attitude has settled");
    r.number("settle_deg", f.rotor.settle_deg, Range::in(0.1, 90.0), "deg",
             "settled: within this of the attitude, tilt rate below 0.2 rad/s");
    r.number("camera_elevation_max_deg", f.rotor.camera_elevation_max_deg, Range::in(0.0, 90.0), "deg",
             "max_margin with the depth camera on: its optical axis at most this far from the horizon (90 = any)");
    r.flag("planner_reference", f.rotor.planner_reference,
           "tell the planner: tilt envelope measured from the attitude, path orientations re-expressed for it");
  });
}

template <class V>
void describe(ScenarioSpec& s, V& v) {
  using config::Range;
  v.text("name", s.name, "used in output folders and summaries: letters, digits and -_.+=,@, not starting with . (no /, no ..)");
  v.text("experiment", s.experiment, "the experiment this scenario belongs to (reports group by it), e.g. e6");
  v.string_map("labels", s.labels, "free-form labels for reports, e.g. {geometry: centred}");
  v.integer("seed", s.seed, Range::at_least(0), "", "default seed (run/trials --seed override it)");
  v.custom("profile", "name", "settings applied below the file's own (sim/profiles.hpp): faithful = the paper's mechanisms where issue 13 added safety options; `omnidwa config --profiles`");
  v.custom("vehicle", "file", "required: the vehicle file (planner model, `simulation:`, `body:`; docs/vehicle.md)");
  v.custom("world", "mapping",
           "known_meshes, unknown_meshes (FILE or {file, pose: {position, rpy_deg | quaternion}, scale}), sdf (FILE or "
           "{file, model_paths, unknown_models, skip_models, plane_size_m, non_static, world, use_environment}), "
           "unknown_boxes, moving_obstacles (docs/maps.md)");
  v.custom("path", "mapping", "required: exactly one of waypoints, file, spline or plan {start, goal, planner, time_s, iterations, margin_m} (see the example)");
  v.custom("start", "pose", "{position: [x, y, z], orientation: [w, x, y, z]}; default: the first waypoint");
  v.group("planner", s.planner, "the 6D-DWA (PlannerConfig, docs/planner.md)");
  v.section("map", "the static map build (io::StaticMapParams) and the local map (LocalMapParams)", [&](auto& m) {
    describe(s.map, m);
    describe(s.local_map, m);
    m.flag("cache", s.map_cache, "read and write the static-map cache");
  });
  v.group("simulation", s.sim, "the closed loop (SimulationSpec)");
  v.group("perception", s.perception, "depth camera and O_u (PerceptionSpec)");
  v.group("threats", s.threats, "where the supervisor's threat messages come from (ThreatSpec)");
  v.group("evasion", s.evasion, "the evasion manoeuvre (EvasionParams, paper II-D)");
  v.group("supervisor", s.supervisor, "the supervisor state machine (SupervisorParams)");
  v.group("facing", s.facing, "beyond the paper: which O_u points eqs. 7-9 see (FacingParams)");
  v.group("recovery", s.recovery, "beyond the paper: stall recovery by a global detour (RecoveryParams, docs/global-planning.md)");
  v.group("faults", s.faults, "injected faults (issue 15, FaultSpec, docs/reliability.md); all off by default");
  v.group("robustness", s.robustness, "the stack's answers to late or lost odometry (StatePredictionParams, docs/reliability.md)");
  v.group("randomization", s.randomization, "per-trial jitter for `omnidwa trials` (RandomizationSpec)");
  v.group("log", s.log, "optional content of log.jsonl for `omnidwa view` (LogSpec, docs/log.md)");
}

}  // namespace omnidwa::sim
