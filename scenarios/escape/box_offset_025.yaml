# Escape suite (issue 14, deliverable 4): the known box 0.25 m OFF the path.
# worlds/escape_box_025.stl: the box of box_centred.yaml at y = 0.25 (y in [-0.2, 0.7]).
# Standard (paper) weights as e5_detour.
# The path is the straight spline from start to goal: the point is that it is blocked (stall
# recovery, on below, detours around it; the *_plan.yaml variants give start and goal only).
name: escape_box_offset_025
seed: 22
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/escape_box_025.stl]
path:
  spline: {control_points: [[0, 0, 1.5], [9, 0, 1.5]], step_m: 0.1, orientation: tangent_yaw}
planner:
  sampler: {kind: adaptive, samples: 5000}
  weights:
    standard: {goal: 40, path: 20, head: 30, look: 10, clear: 0, face: 0}
simulation: {timeout_s: 60}
supervisor: {stall_time_s: 10}
randomization: {start_position_m: [0.2, 0.2, 0.1], start_yaw_deg: 5}
# Stall recovery (issue 14, docs/global-planning.md): on in this suite; off = the paper.
recovery: {enabled: true}
