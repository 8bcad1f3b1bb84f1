#pragma once
// The C++17 boundary between ROS 1 and omnidwa (docs/ros.md "The C++17 boundary"). ROS 1's
// headers do not compile as C++20 and omnidwa needs C++20, so the nodes (C++17, roscpp) see
// only this header: plain arrays, vectors and strings, no Eigen, no omnidwa types. The
// adapter library behind it (bridge_planner.cpp, bridge_sim.cpp; C++20) links omnidwa's
// libraries privately and only converts: every setting comes from the scenario file's reader
// (sim::load_scenario), every check from omnidwa's own validate().
//
// Frames: W is the world frame (z up), B the body frame; a twist is (v_B, omega_B) in B, the
// planner's command convention (omnidwa/geometry.hpp). Quaternions are (w, x, y, z).
// Nothing here is thread-safe: each object is used from one thread (the node's spinner).
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace omnidwa_ros {

using Vec3d = std::array<double, 3>;
struct QuatD {
  double w = 1.0, x = 0.0, y = 0.0, z = 0.0;
};
struct PoseD {
  Vec3d p_W{};
  QuatD q_W_B{};
};
struct TwistD {
  Vec3d v_B{};
  Vec3d omega_B{};
};
struct ThreatD {
  int id = -1;
  double stamp_s = 0.0;
  Vec3d p_W{};
  Vec3d v_W{};
  double radius_m = 0.0;
};
//! The weights of eq. 2, one per cost term (goal, path, head, look, clear, face).
using Weights = std::array<double, 6>;

//! Why an input is rejected at the boundary ("" when it is usable). The texts name the input
//! and the problem ("odometry: non-finite position (nan, 0, 1.5)", "odometry: quaternion norm
//! 1.2 is not 1", "path: empty", "path: waypoint 3 ...").
std::string odometry_problem(const PoseD& T_W_B, const TwistD& twist_B);
std::string path_problem(const std::vector<PoseD>& poses);
//! The first non-finite point of a cloud ("cloud: point 17 of 300 is not finite (nan, 0, 1)").
std::string cloud_problem(const std::vector<Vec3d>& points);

//! One logged rollout for the markers: positions in W, J (NaN when rejected).
struct RolloutViz {
  std::vector<Vec3d> p_W;
  double total = 0.0;
  bool rejected = false;
  bool chosen = false;
};

//! What one planning cycle decided (PlannerStatus.msg's fields, plus what the markers need).
struct CycleResult {
  TwistD command_B;
  std::string state, mode, plan_status, message;
  bool planned = false;
  bool goal_reached = false;
  std::array<double, 6> costs{}, weighted{};
  double total = 0.0;
  std::size_t sampled = 0, evaluated = 0, feasible = 0, pruned = 0;
  std::size_t rejected_static = 0, rejected_unknown = 0, rejected_tilt = 0, rejected_unobserved = 0;
  double planning_time_s = 0.0, progress_m = 0.0, path_length_m = 0.0;
  std::size_t threats = 0, threats_at_risk = 0, unknown_points = 0;
  std::vector<std::string> transitions;
  // markers
  std::vector<RolloutViz> rollouts;     //!< chosen, best others, rejected (planner log_rollouts)
  std::vector<Vec3d> sphere_centres_W;  //!< the vehicle's collision spheres at the cycle's pose
  std::vector<double> sphere_radii_m;   //!< ... inflated radii
  std::vector<Vec3d> unknown_W;         //!< O_u voxel centres (at most PlannerSettings::max_unknown_markers)
  Vec3d local_goal_W{}, lookahead_W{};
};

struct PlannerSettings {
  std::string scenario_file;            //!< the scenario YAML (vehicle, planner, weights, perception, evasion, ...)
  std::vector<std::string> overrides;   //!< "KEY=VALUE" like `omnidwa run --set`
  std::string cache_dir;                //!< static-map cache: "" = omnidwa's default (as `omnidwa run`), "none" = none
  std::int64_t seed = -1;               //!< planner's random seed (-1: the scenario's)
  int marker_rollouts = 30;             //!< K for the markers (best K, K rejected); 0 = none
  int max_unknown_markers = 2000;
  //! "" = none; else every cycle's record (and the supervisor's transitions) in omnidwa's log
  //! schema (docs/log.md, io::write_cycle), as `omnidwa run` writes log.jsonl.
  std::string log_file;
};

//! The robot's pipeline (omnidwa::AutonomyStack) built from a scenario file: its static map
//! (the known meshes), vehicle, planner, evasion, perception and supervisor settings.
class PlannerBridge {
 public:
  //! Throws std::runtime_error naming the file and the problem.
  explicit PlannerBridge(const PlannerSettings& settings);
  ~PlannerBridge();
  PlannerBridge(const PlannerBridge&) = delete;
  PlannerBridge& operator=(const PlannerBridge&) = delete;

  //! Sets the path (after path_problem() said ""); returns the problem otherwise (path unchanged).
  std::string set_path(const std::vector<PoseD>& poses);
  void clear_path();
  bool has_path() const;
  //! The scenario file's path.
  std::vector<PoseD> scenario_path() const;
  //! A depth frame: points in W (finite: see cloud_problem), the camera's origin in W.
  void on_cloud(double t_s, const std::vector<Vec3d>& points_W, const Vec3d& origin_W);
  //! The current threat set (used when the scenario's threats.source is artificial).
  void on_threats(const std::vector<ThreatD>& threats);
  //! One planning cycle at t_s from validated odometry. Valid until the next call.
  const CycleResult& plan(double t_s, const PoseD& T_W_B, const TwistD& twist_B);
  //! Fills the markers' fields of the last result (rollouts, spheres, O_u, goal); reads only.
  void fill_markers(CycleResult& r) const;
  //! Forgets progress, O_u, threats and evasion (a fresh stack, same settings, same path).
  void reset();

  //! The weights of both modes; set_weights validates (returns every problem, "" when set).
  Weights weights(bool agile) const;
  std::string set_weights(const Weights& standard, const Weights& agile);

  double period_s() const;
  bool camera() const;             //!< perception.camera: clouds feed O_u
  bool threats_artificial() const; //!< threats.source: artificial (threat topic)
  std::string scenario_name() const;
  std::vector<std::string> cost_term_names() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! One moving obstacle of the simulated world, for the markers.
struct MovingViz {
  Vec3d p_W{};
  double radius_m = 0.0;
  Vec3d size_m{};  //!< boxes (radius 0)
};

//! omnidwa's simulator (vehicle dynamics, world, depth camera, ground truth, the paper's
//! artificial threat messages) stepped one physics step at a time, as in sim::run_trial.
class SimBridge {
 public:
  SimBridge(const std::string& scenario_file, const std::vector<std::string>& overrides, const std::string& cache_dir,
            std::int64_t seed);
  ~SimBridge();
  SimBridge(const SimBridge&) = delete;
  SimBridge& operator=(const SimBridge&) = delete;

  double physics_dt_s() const;
  std::int64_t plan_every_steps() const;   //!< planner.period_s / dt
  std::int64_t frame_every_steps() const;  //!< 0 without the camera
  std::int64_t max_steps() const;          //!< simulation.timeout_s / dt
  double command_latency_s() const;        //!< simulation.latency (fixed_s)
  std::int64_t step_index() const;
  double time_s() const;

  PoseD pose() const;
  TwistD twist_B() const;
  //! Applies from the next advance() on (a non-finite twist is refused: returns false).
  bool set_command(const TwistD& twist_B);
  //! One physics step: vehicle, world, ground truth.
  void advance();
  bool collided() const;
  std::string last_event() const;
  double clearance_since_last_m();  //!< min ground-truth clearance since the last call (capped)
  double min_clearance_m() const;
  double distance_m() const;

  //! A depth frame at the current pose: points in the camera frame C (z forward: the optical
  //! axis, as omnidwa's camera model), and T_B_C.
  std::vector<Vec3d> capture_points_C();
  PoseD T_B_C() const;
  //! The paper's artificial threat messages at the current time (ground truth latency_s ago,
  //! plus noise); empty unless threats.source is artificial.
  std::vector<ThreatD> artificial_threats();
  bool threats_artificial() const;
  std::vector<PoseD> path() const;
  std::vector<MovingViz> moving_obstacles() const;
  //! The known and unknown meshes' triangles (W), 3 vertices each, for the world marker.
  std::vector<Vec3d> world_triangles_W(bool known) const;
  std::string scenario_name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omnidwa_ros
