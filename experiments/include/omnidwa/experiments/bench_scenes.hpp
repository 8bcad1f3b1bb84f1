#pragma once
// Synthetic planning scenes for benchmarks (Google Benchmark in bench/ and `omnidwa bench`):
// a realistic state and path in a local map of a chosen number of obstacle points.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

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

}  // namespace omnidwa::experiments
