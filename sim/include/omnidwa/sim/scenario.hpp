#pragma once
// A scenario: everything one closed-loop trial needs, as plain structs. The defaults live here;
// the settings' keys, ranges and docs in scenario_settings.hpp; the YAML adapter (scenario_io.hpp)
// only converts.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "omnidwa/evasion.hpp"
#include "omnidwa/facing_rule.hpp"
#include "omnidwa/global_path.hpp"
#include "omnidwa/io/map_cache.hpp"
#include "omnidwa/io/mesh_entry.hpp"
#include "omnidwa/io/sdf_world.hpp"
#include "omnidwa/local_map.hpp"
#include "omnidwa/observed_space.hpp"
#include "omnidwa/path_recovery.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa/state_prediction.hpp"
#include "omnidwa/supervisor.hpp"
#include "omnidwa/tracking.hpp"
#include "omnidwa/unknown_obstacles.hpp"
#include "omnidwa/sim/depth_camera.hpp"
#include "omnidwa/sim/faults.hpp"
#include "omnidwa/sim/ground_truth.hpp"
#include "omnidwa/sim/vehicle_sim.hpp"
#include "omnidwa/vehicle.hpp"

namespace omnidwa::sim {

struct BoxSpec {
  Vec3 center_W = Vec3::Zero();
  Vec3 size_m = Vec3::Ones();
  Quat q_W = Quat::Identity();
};

struct MovingObstacleSpec {
  enum Kind { Sphere, Box };
  Kind kind = Sphere;
  Vec3 p0_W = Vec3::Zero();  //!< position at start_time_s
  Vec3 v_W = Vec3::Zero();   //!< constant velocity [m/s]
  double radius_m = 0.2;     //!< Sphere
  Vec3 size_m = Vec3::Constant(0.3);  //!< Box
  double start_time_s = 0.0;
};

//! `world.sdf`: a Gazebo world whose collisions the reader turned into mesh entries.
struct SdfSpec {
  std::filesystem::path file;   //!< absolute
  io::SdfWorldOptions options;  //!< model_paths absolute
};

struct WorldSpec {
  //! The planner's static map: mesh files (absolute; with pose and scale) and, after them, the
  //! collisions of `sdf` (shapes and meshes, already placed).
  std::vector<io::MeshEntry> known_meshes;
  std::vector<io::MeshEntry> unknown_meshes;  //!< in the world, not in the map
  std::optional<SdfSpec> sdf;                 //!< where known/unknown_meshes' SDF part came from
  std::vector<BoxSpec> unknown_boxes;                 //!< in the world, not in the map
  std::vector<MovingObstacleSpec> moving;
};

struct LatencySpec {
  enum Mode { Fixed, Measured };
  Mode mode = Fixed;
  double fixed_s = 0.0;  //!< Fixed: the command computed at t applies from t + fixed_s
};

struct SimulationSpec {
  double timeout_s = 120.0;        //!< simulated time limit -> Timeout (stall: SupervisorParams)
  LatencySpec latency;
  double ground_truth_cap_m = 2.0; //!< clearance above this is reported as this
  //! Conservative skipping of exact ground-truth checks (YAML: ground_truth_skip,
  //! ground_truth_tolerance_m, ..._tolerance_fraction, ..._contact_band_m, ..._max_interval_s).
  GroundTruthSkipParams ground_truth;
  std::vector<std::string> validate() const;
};

//! The depth camera and the unknown-obstacle pipeline (O_u, paper II-B last paragraph).
struct PerceptionSpec {
  bool camera = false;             //!< simulate the depth camera and build O_u from it
  //! Fly blind on purpose: allows unknown obstacles (world.unknown_boxes / unknown_meshes)
  //! without the camera, and moving obstacles without the camera and a threat source, which
  //! ScenarioSpec::validate() otherwise rejects (the planner would fly into what it cannot
  //! see). Contradicts `camera`.
  bool blind = false;
  DepthCameraParams camera_params;
  UnknownObstacleParams unknown;
  ObservedSpaceParams observed;    //!< recent frames for the braking rule (planner.braking_rule)
};

//! Where the supervisor's threat messages come from (paper II-D).
struct ThreatSpec {
  enum Source { None, Artificial, Tracker };
  //! Artificial: one message per moving obstacle per supervisor cycle, from ground truth
  //! (the paper's experiments). Tracker: clusters of the camera's non-static points tracked by
  //! a constant-velocity Kalman filter (beyond the paper; needs perception.camera).
  Source source = None;
  double latency_s = 0.1;          //!< artificial: the message describes the state this long ago
  double position_noise_m = 0.0;   //!< artificial: Gaussian noise std dev per axis
  double velocity_noise_mps = 0.0;
  double cluster_tolerance_m = 0.25;  //!< tracker: Euclidean clustering
  int cluster_min_points = 3;
  ThreatTrackerParams tracker;
  std::vector<std::string> validate() const;
};

//! What the flight log (log.jsonl, docs/log.md) records beyond its default fields; all 0: the
//! default log (the same bytes as without these settings).
struct LogSpec {
  int rollouts = 0;        //!< K: per cycle the chosen rollout, the K best others and up to K rejected
  int unknown_sample = 0;  //!< at most this many O_u voxel centres per cycle (every ceil(|O_u| / M)-th)
  bool threats = false;    //!< the cycle's threat messages (artificial ones, or the tracker's tracks)
  std::vector<std::string> validate() const;
};

//! Per-trial randomisation for Monte-Carlo trials (omnidwa trials); all zero = none.
struct RandomizationSpec {
  Vec3 start_position_m = Vec3::Zero();  //!< uniform jitter half-width per axis
  double start_yaw_deg = 0.0;            //!< uniform jitter half-width
  Vec3 obstacle_position_m = Vec3::Zero();  //!< jitter of unknown boxes and moving obstacles
};

//! `path: {plan: {...}}` (issue 14): the path is planned from start to goal by the global
//! planner (omnidwa::global) when the scenario is loaded (sim::plan_scenario_path).
struct PathPlanSpec {
  Pose start;
  Pose goal;
  std::string planner = "bitstar";  //!< rrtstar | informed_rrtstar | bitstar
  double time_s = 1.0;              //!< wall-clock cap of the search [s]
  int iterations = 4000;            //!< the deterministic stop
  double margin_m = 3.0;            //!< the search box: start and goal's bounding box + this
};

struct ScenarioSpec {
  std::string name = "scenario";
  std::string experiment;                     //!< the experiment it belongs to ("e6"), for reports
  std::string profile;                        //!< the profile applied (sim/profiles.hpp), "" = none
  std::map<std::string, std::string> labels;  //!< free-form labels for reports ("geometry": "centred")
  std::filesystem::path file;  //!< where it was loaded from (empty if built in code)
  std::uint64_t seed = 1;
  std::filesystem::path vehicle_file;  //!< the vehicle file it was read from (empty if built in code)
  VehicleModel vehicle;        //!< the planner's model
  BodyGeometry body;           //!< true geometry (ground truth)
  VehicleSimParams dynamics = VehicleSimParams::omnicopter_default();
  PlannerConfig planner;
  io::StaticMapParams map;
  LocalMapParams local_map;
  bool map_cache = true;
  WorldSpec world;
  GlobalPath path;             //!< empty until plan_scenario_path when path_plan is set
  std::optional<PathPlanSpec> path_plan;  //!< `path: {plan: ...}`
  std::optional<Pose> start;   //!< default: the first waypoint
  SimulationSpec sim;
  RandomizationSpec randomization;
  PerceptionSpec perception;
  ThreatSpec threats;
  EvasionParams evasion;
  SupervisorParams supervisor;  //!< incl. stall_time_s / stall_progress_m (-> Stalled)
  FacingParams facing;          //!< which O_u points the soft terms and the Agile switch see
  LogSpec log;                  //!< optional log content (rollouts, O_u sample)
  RecoveryParams recovery;      //!< stall recovery (issue 14; off: the paper)
  FaultSpec faults;             //!< injected faults (issue 15, faults.hpp); all off by default
  //! The stack's answers to late or missing odometry (issue 15, state_prediction.hpp);
  //! latency_s is set by run_trial from simulation.latency (fixed mode).
  StatePredictionParams robustness;

  //! Every problem of every part (vehicle, planner, map, simulation), naming the field.
  std::vector<std::string> validate() const;
  //! The part of validate() about what the vehicle can perceive: unknown obstacles need
  //! perception.camera, moving obstacles the camera or a threat source, unless
  //! perception.blind says it flies blind on purpose. Names the first offending world entry
  //! ("world.unknown_boxes[0]: ...", so the reader gives its line) and the fix.
  std::vector<std::string> perception_problems() const;
};

}  // namespace omnidwa::sim
