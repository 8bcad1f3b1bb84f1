#pragma once
// A scenario: everything one closed-loop trial needs, as plain structs. The YAML adapter
// (scenario_io.hpp) only converts; the defaults live here.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "omnidwa/global_path.hpp"
#include "omnidwa/io/map_cache.hpp"
#include "omnidwa/local_map.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa/sim/depth_camera.hpp"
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

struct WorldSpec {
  std::vector<std::filesystem::path> known_meshes;    //!< the planner's STL map (absolute)
  std::vector<std::filesystem::path> unknown_meshes;  //!< in the world, not in the map
  std::vector<BoxSpec> unknown_boxes;                 //!< in the world, not in the map
  std::vector<MovingObstacleSpec> moving;
};

struct LatencySpec {
  enum Mode { Fixed, Measured };
  Mode mode = Fixed;
  double fixed_s = 0.0;  //!< Fixed: the command computed at t applies from t + fixed_s
};

struct SimulationSpec {
  double timeout_s = 120.0;        //!< simulated time limit -> Timeout
  double stall_time_s = 15.0;      //!< no progress of stall_progress_m for this long -> Stalled
  double stall_progress_m = 0.1;
  LatencySpec latency;
  double ground_truth_cap_m = 2.0; //!< clearance above this is reported as this
  std::vector<std::string> validate() const;
};

//! Per-trial randomisation for Monte-Carlo trials (omnidwa trials); all zero = none.
struct RandomizationSpec {
  Vec3 start_position_m = Vec3::Zero();  //!< uniform jitter half-width per axis
  double start_yaw_deg = 0.0;            //!< uniform jitter half-width
  Vec3 obstacle_position_m = Vec3::Zero();  //!< jitter of unknown boxes and moving obstacles
};

struct ScenarioSpec {
  std::string name = "scenario";
  std::filesystem::path file;  //!< where it was loaded from (empty if built in code)
  std::uint64_t seed = 1;
  VehicleModel vehicle;        //!< the planner's model
  BodyGeometry body;           //!< true geometry (ground truth)
  VehicleSimParams dynamics = VehicleSimParams::omnicopter_default();
  PlannerConfig planner;
  io::StaticMapParams map;
  LocalMapParams local_map;
  bool map_cache = true;
  WorldSpec world;
  GlobalPath path;
  std::optional<Pose> start;   //!< default: the first waypoint
  SimulationSpec sim;
  RandomizationSpec randomization;

  //! Every problem of every part (vehicle, planner, map, simulation), naming the field.
  std::vector<std::string> validate() const;
};

}  // namespace omnidwa::sim
