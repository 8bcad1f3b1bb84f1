#pragma once
// Synthetic planning scenes for benchmarks (Google Benchmark in bench/ and `omnidwa bench`):
// a realistic state and path in a local map of a chosen number of obstacle points.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "omnidwa/depth_frame.hpp"
#include "omnidwa/global_path.hpp"
#include "omnidwa/local_map.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa/vehicle.hpp"

namespace omnidwa::experiments {

enum class SceneKind {
  Room,     //!< points on the walls, floor and ceiling of a 7 x 7 x 3.5 m room around the vehicle
  Clutter,  //!< points on many small boxes filling the space around the vehicle (dense clutter)
};
const char* to_string(SceneKind k);

struct BenchScene {
  std::vector<Vec3> static_points_W;  //!< exactly the requested count (0 allowed)
  std::vector<Vec3> unknown_points_W; //!< O_u (a small cluster ahead and to the side)
  GlobalPath path;                    //!< curved dense-waypoint path through the vehicle
  VehicleState state;                 //!< mid-flight: on the path, moving along it
};

//! The default omnicopter's ten-sphere model and inflation (sim/omnicopter.hpp, the numbers
//! of vehicles/omnicopter.yaml), for benchmarks that must not read files. The camera stays at
//! CameraMount's default (body origin, looking along +x) and the limits at Limits' defaults.
VehicleModel bench_vehicle();

//! Deterministic for (kind, points, seed). Every obstacle point keeps at least 0.9 m from the
//! vehicle, so part of the samples are feasible and part collide, as in flight.
BenchScene make_bench_scene(SceneKind kind, std::size_t static_points, std::uint64_t seed = 1);

//! The hard case of issue 16: the room scene of make_bench_scene (static_points on its walls)
//! and, ahead of the vehicle on its path, an unknown box (1.0 x 1.2 x 1.4 m, near face 1.0 m
//! and far face 2.0 m from the vehicle body origin) that O_u sees through a real rendered depth frame:
//! the box alone is ray cast (sim::DepthCamera, Embree) from bench_camera_vehicle()'s camera
//! at width_px x height_px, 87 deg field of view, 0.2-6 m, no noise; the frame's points go
//! through UnknownObstacleMap (memory Ttl, range 0.2-5 m) with the voxel size (searched by
//! bisection in [0.01, 0.5] m) whose voxel count is nearest `unknown_points`; O_u is that
//! map's centroids (unknown_points_W, key order). Deterministic.
struct CameraBoxScene {
  BenchScene scene;
  DepthFrame frame;           //!< the rendered frame (depth image, camera, pose, points)
  double voxel_size_m = 0.0;  //!< the O_u voxel edge that gave unknown_points_W
  //! With render_room: the same view with the room's walls, floor and ceiling (0.1 m thick
  //! boxes whose inner faces hold static_points_W) rendered too, so every pixel returns.
  DepthFrame frame_with_room;
};
CameraBoxScene make_camera_box_scene(std::size_t unknown_points, std::size_t static_points = 10000,
                                     int width_px = 640, int height_px = 480, bool render_room = false);

//! bench_vehicle() with the omnicopter's forward camera mount (sim::omnicopter::camera_mount()).
VehicleModel bench_camera_vehicle();

}  // namespace omnidwa::experiments
