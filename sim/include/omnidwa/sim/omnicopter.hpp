#pragma once
// The reference omnicopter, defined once: the rotor layout (positions, thrust directions,
// drag-torque signs, motor figures), the true body (ground truth) and the planner's
// ten-sphere model. The simulator's defaults (omnicopter_rotors(),
// BodyGeometry::omnicopter_default(), RotorSpec's defaults), the benchmark vehicle
// (experiments/bench_scenes.hpp) and vehicles/omnicopter.yaml (checked against this by
// tests/unit/sim/test_omnicopter.cpp) all come from here. Body frame B: x forward, y left,
// z up; metres, seconds, newtons.
//
// One known disagreement, kept because every flight's ground truth depends on it: the TRUE
// body's rotor discs (body_rotor_center_B) lie kRotorDistance_m from the body z AXIS
// (|c| = 0.4610 m from the origin), while the rotors of the dynamics and the planner's rotor
// spheres (rotor_position_B) lie kRotorDistance_m from the body ORIGIN (horizontal radius
// 0.43875 m), 1.1 cm further in.
#include <array>
#include <vector>

#include "omnidwa/geometry.hpp"
#include "omnidwa/vehicle.hpp"

namespace omnidwa::sim::omnicopter {

// ---- rotor layout (paper section II-B: eight fixed, unidirectional rotors)
inline constexpr int kRotorCount = 8;
//! Rotor k (0-based) sits at azimuth kRotorAzimuth0_deg + kRotorAzimuthStep_deg k about body z.
inline constexpr double kRotorAzimuth0_deg = 22.5;
inline constexpr double kRotorAzimuthStep_deg = 45.0;
//! Distance of each rotor centre from the body origin [m].
inline constexpr double kRotorDistance_m = 0.45;
//! Height of the rotor centres [m]: +kRotorHeight_m for even k, -kRotorHeight_m for odd k.
inline constexpr double kRotorHeight_m = 0.10;
//! Thrust direction d_k = (u_k e_z + sqrt(2) s_k t_k) / sqrt(3), t_k = (-sin a_k, cos a_k, 0)
//! the tangent at the rotor's azimuth: 54.7356 deg (acos(1/sqrt 3)) from body z, no radial part.
inline constexpr std::array<int, kRotorCount> kThrustUpSign{1, 1, -1, -1, 1, 1, -1, -1};       //!< u_k
inline constexpr std::array<int, kRotorCount> kThrustTangentSign{1, -1, -1, 1, 1, -1, -1, 1};  //!< s_k
inline constexpr double kRotorMaxThrust_N = 37.0;     //!< thrust range [0, 37] N
inline constexpr double kRotorTimeConstant_s = 0.03;  //!< first-order motor lag
//! |drag-torque coefficient| [m]; the sign alternates with the spin: -k even, +k odd.
inline constexpr double kRotorTorqueCoeff_m = 0.016;

//! a_k = (kRotorAzimuth0_deg + kRotorAzimuthStep_deg k) pi / 180 [rad].
double rotor_azimuth_rad(int k);
//! +kRotorHeight_m (k even) or -kRotorHeight_m (k odd) [m].
double rotor_z_m(int k);
//! sqrt(kRotorDistance_m^2 - kRotorHeight_m^2) = 0.43874821936960610 m.
double rotor_horizontal_radius_m();
//! (r cos a_k, r sin a_k, z_k) with r = rotor_horizontal_radius_m(): |p| = kRotorDistance_m.
Vec3 rotor_position_B(int k);
//! d_k (above), unit.
Vec3 rotor_thrust_dir_B(int k);
//! -kRotorTorqueCoeff_m (k even), +kRotorTorqueCoeff_m (k odd).
double rotor_torque_coeff_m(int k);

// ---- the true body (ground truth, docs/simulator.md "Ground truth")
//! Central box, full extents [m].
Vec3 body_box_size_m();
//! Arm cross-section: boxes kArmWidth_m x kArmWidth_m, from the origin to each rotor disc.
inline constexpr double kArmWidth_m = 0.03;
//! Rotor discs: cylinders of this radius and full height [m].
inline constexpr double kRotorDiscRadius_m = 0.10;
inline constexpr double kRotorDiscThickness_m = 0.02;
//! Centre of rotor disc k of the true body: (kRotorDistance_m cos a_k, kRotorDistance_m sin a_k,
//! z_k), i.e. kRotorDistance_m from the body z axis (see the note at the top).
Vec3 body_rotor_center_B(int k);

// ---- the planner's sphere model (vehicles/omnicopter.yaml; paper Fig. 2)
//! Rotor spheres: centred on rotor_position_B(k), radius 0.10 m propeller + 0.02 m guard.
inline constexpr double kRotorSphereRadius_m = 0.12;
//! Two body spheres at y = +-kBodySphereOffsetY_m covering the two halves of the central box.
inline constexpr double kBodySphereOffsetY_m = 0.1175;
inline constexpr double kBodySphereRadius_m = 0.291;
inline constexpr double kInflation_m = 0.05;  //!< r_inf - r
//! The ten spheres: rotors 0..7, then the body spheres at +y and -y.
std::vector<Sphere> planner_spheres();
//! The forward depth camera: at (0.25, 0, 0) looking along body +x (q = [0.5, -0.5, 0.5, -0.5]).
CameraMount camera_mount();
//! name "omnicopter", planner_spheres(), kInflation_m, camera_mount(), Limits' defaults: the
//! model vehicles/omnicopter.yaml describes (its sphere centres are these, correctly
//! rounded to 17 digits and mirror-symmetric; they differ from them by at most 2 ulp).
VehicleModel planner_model();

}  // namespace omnidwa::sim::omnicopter
