#pragma once
// The default vehicle's sphere model built in code (same numbers as vehicles/omnicopter.yaml),
// for core tests that must not read files.
#include <cmath>

#include "omnidwa/vehicle.hpp"

namespace omnidwa::test {

inline VehicleModel omnicopter() {
  VehicleModel v;
  v.name = "omnicopter";
  for (int k = 0; k < 8; ++k) {
    const double a = (22.5 + 45.0 * k) * M_PI / 180.0;
    v.spheres.push_back({Vec3(0.43875 * std::cos(a), 0.43875 * std::sin(a), k % 2 ? -0.1 : 0.1), 0.12});
  }
  v.spheres.push_back({Vec3(0, 0.1175, 0), 0.291});
  v.spheres.push_back({Vec3(0, -0.1175, 0), 0.291});
  v.inflation_m = 0.05;
  Eigen::Matrix3d R;
  R.col(0) = Vec3(0, -1, 0);
  R.col(1) = Vec3(0, 0, -1);
  R.col(2) = Vec3(1, 0, 0);
  v.camera.T_B_C = {Vec3(0.25, 0, 0), Quat(R)};
  return v;
}

}  // namespace omnidwa::test

#include "omnidwa/evasion.hpp"
#include "omnidwa/supervisor.hpp"
#include "omnidwa/unknown_obstacles.hpp"

namespace omnidwa::test {

//! The paper's evasion (II-D): the first free candidate in order, abort when all are blocked
//! (the defaults add the farthest choice and the partial fallback, test_safety_fallbacks.cpp).
inline EvasionParams paper_evasion() {
  EvasionParams p;
  p.choice = EvasionChoice::First;
  p.partial_fallback = false;
  p.through_cpa = false;
  p.safety_margin_m = 0.0;
  return p;
}
//! The paper's O_u memory (TTL, one frame puts a voxel in O_u) and supervisor (no threat memory).
inline UnknownObstacleParams ttl_memory() {
  UnknownObstacleParams p;
  p.memory = ObstacleMemory::Ttl;
  p.confirm_frames = 1;
  return p;
}
inline SupervisorParams paper_supervisor() {
  SupervisorParams p;
  p.threat_memory = false;
  return p;
}

}  // namespace omnidwa::test
