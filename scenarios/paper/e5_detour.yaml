# E5, second scenario (paper section III-D, Fig. 7): a known static obstacle makes the global
# path infeasible; the planner must detour and rejoin. The box (scenarios/worlds/
# box_offset.stl = `omnidwa make-world box --offset 0.7`: 0.6 x 0.6 x 3 m at x = 4, y in
# [0.4, 1.0], z in [0, 3]) is in the planner's map. The straight path along +x at z = 1.5 m
# passes 0.4 m from its face, but the vehicle's inflated sphere model reaches 0.62 m from its
# centre: flying the path would hit the box, so the vehicle must leave it by ~0.2 m or turn
# its narrower side to it. Expected: detour with safe clearance, converge back onto the path
# (outcome `success`, max cross-track error ~0.2 m, the mean far below it).
# Why not a box ON the path: with the paper's cost (C_goal pulls the rollout END towards a
# local goal 1 m ahead on the path; C_path is the minimum over the rollout), a box across
# the path is a local minimum: every rollout that gets around it ends farther from the local
# goal than stopping in front of it, so the vehicle halts (we measured `stalled` in front of
# a centred box and at offsets 0.25 and 0.45 m; at 0.6 m, 1 of 3 randomised trials detoured,
# the others halted; at 0.7 m, 4 of 4 detoured).
name: e5_detour
experiment: e5
labels: {obstacle: detour}
seed: 5
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/box_offset.stl]
path:
  spline:
    control_points: [[0, 0, 1.5], [4, 0, 1.5], [8, 0, 1.5]]
    step_m: 0.1
    orientation: fixed
planner:
  sampler: {kind: adaptive, samples: 5000}
  weights:
    standard: {goal: 40, path: 20, head: 30, look: 10, clear: 0, face: 0}
simulation:
  timeout_s: 60
supervisor:
  stall_time_s: 15
randomization:
  start_position_m: [0.2, 0.2, 0.1]
  start_yaw_deg: 5
