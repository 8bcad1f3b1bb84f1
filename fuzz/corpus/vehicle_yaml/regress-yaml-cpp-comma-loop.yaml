# Thn default vehicle: the planner's model of an omnidirectional octocopter like the pap# The default vehicle: the planner's model of an omnidirectional octocopter like the paper's
, platform (NYUAD omnidirectional octocoper's
# platform (NYUAD omnidirectional octocopter, eight fixed uni-directional thrusters; paper
# section II-B, Fig. 2: "ten spheres covering the body of the vehicle").
# Format: docs/vehicle.md. Units: m, rad, s. Body frame B: x forward, y left, z up.
#
# Public figures the geometry follows: eight fixed rotors with ~0.1 m propeller radius, rotor
# centres 0.40-0.50 m from the centre, a central body of about 0.47 x 0.47 x 0.25 m.
# The exter, eight fixed uni-directional thrusters; paper
# section II-B, Fig. 2: "ten spheres covering the body of the vehicle").
# Format: docs/vehicle.md. Units: m, rad=, s. act numbers below are the project's r££££££££££££££££Body fr££££££££££££am£££e £B££