# The default vehicle: the planner's model of an omnidirectional octocopter like the paper's
# platform (NYUAD omnidirectional octocopter, eight fixed uni-directional thrusters; paper
# section II-B, Fig. 2: "ten spheres covering the body of the vehicle").
# Format: docs/vehicle.md. Units: m, rad, s. Body frame B: x forward, y left, z up.
#
# Public figures the geometry follows: eight fixed rotors with ~0.1 m propeller radius, rotor
# centres 0.40-0.50 m from the centre, a central body of about 0.47 x 0.47 x 0.25 m.
# The exact numbers below are the project's reference geometry, shared with the simulator and
# the slot-gap worlds (change them together).
name: omnicopter

spheres:
  # Eight rotor spheres, radius 0.12 m = 0.10 m propeller + 0.02 m guard. Rotor centres lie
  # 0.45 m from the body origin at azimuths 22.5 + 45 k deg (k = 0..7) in the body xy-plane,
  # alternately z = +0.10 m (even k) and -0.10 m (odd k), so the horizontal radius is
  # sqrt(0.45^2 - 0.10^2) = 0.43874821936960610 m:
  #   0.43874821936960610 cos(22.5 deg) = 0.40535049980135118
  #   0.43874821936960610 sin(22.5 deg) = 0.16790167453243224
  - {center: [ 0.40535049980135118,  0.16790167453243224,  0.10], radius_m: 0.12}  # k=0,  22.5 deg
  - {center: [ 0.16790167453243224,  0.40535049980135118, -0.10], radius_m: 0.12}  # k=1,  67.5 deg
  - {center: [-0.16790167453243224,  0.40535049980135118,  0.10], radius_m: 0.12}  # k=2, 112.5 deg
  - {center: [-0.40535049980135118,  0.16790167453243224, -0.10], radius_m: 0.12}  # k=3, 157.5 deg
  - {center: [-0.40535049980135118, -0.16790167453243224,  0.10], radius_m: 0.12}  # k=4, 202.5 deg
  - {center: [-0.16790167453243224, -0.40535049980135118, -0.10], radius_m: 0.12}  # k=5, 247.5 deg
  - {center: [ 0.16790167453243224, -0.40535049980135118,  0.10], radius_m: 0.12}  # k=6, 292.5 deg
  - {center: [ 0.40535049980135118, -0.16790167453243224, -0.10], radius_m: 0.12}  # k=7, 337.5 deg
  # Two body spheres covering the 0.47 x 0.47 x 0.25 m central box, one per half-box
  # (0.47 x 0.235 x 0.25 m, centred at y = +-0.1175 m). Radius = half the half-box diagonal,
  # 0.5 sqrt(0.47^2 + 0.235^2 + 0.25^2) = 0.29096 m, rounded UP to 0.291 m so every box corner
  # is inside.
  - {center: [0.0,  0.1175, 0.0], radius_m: 0.291}
  - {center: [0.0, -0.1175, 0.0], radius_m: 0.291}
# Whole-vehicle bounding sphere (derived, not configured): centre 0, radius 0.45 + 0.12 =
# 0.57 m (the rotor spheres reach farthest; the body spheres reach 0.1175 + 0.291 = 0.4085 m).

# Safety margin added to every sphere radius in collision checks (paper: r_inf). 5 cm absorbs
# controller tracking error and closes the ~1 cm gaps the bare spheres leave along the arms.
inflation_m: 0.05

camera:
  # Forward depth camera at the front face of the body, looking along body +x.
  position: [0.25, 0.0, 0.0]
  # R_B_C has columns (camera x, y, z in B) = (0,-1,0), (0,0,-1), (1,0,0): camera x (right)
  # = body -y, camera y (down) = body -z, optical axis z = body +x. Exactly [w, x, y, z] =
  # [0.5, -0.5, 0.5, -0.5]; the same as {rpy_deg: [-90, 0, -90]}.
  orientation: [0.5, -0.5, 0.5, -0.5]

limits:
  # Per axis, order vx, vy, vz [m/s | m/s^2], wx, wy, wz [rad/s | rad/s^2]; they bound the
  # dynamic window (paper section II-A).
  velocity_max:     [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
  acceleration_max: [1.0, 1.0, 1.0, 1.5, 1.5, 1.5]
