# Escape suite (issue 14, deliverable 4): a wall with a DOOR TO THE SIDE of the path.
# worlds/doorway_side.stl (make-world doorway --door-offset 2.0): wall at x = 5 (0.25 thick,
# 7 m wide, 3.2 m tall) with a 1.8 x 2.5 m door centred 2 m to the side (y in [1.1, 2.9]);
# the straight path hits the wall 1.1 m from the door's edge.
# The path is the straight spline from start to goal: the point is that it is blocked (stall
# recovery, on below, detours around it; the *_plan.yaml variants give start and goal only).
name: escape_door_side
seed: 24
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/doorway_side.stl]
path:
  spline: {control_points: [[0, 0, 1.4], [10, 0, 1.4]], step_m: 0.1, orientation: tangent_yaw}
planner:
  sampler: {kind: adaptive, samples: 5000}
  weights:
    standard: {goal: 40, path: 20, head: 30, look: 10, clear: 0, face: 0}
simulation: {timeout_s: 60}
supervisor: {stall_time_s: 10}
randomization: {start_position_m: [0.2, 0.2, 0.1], start_yaw_deg: 5}
# Stall recovery (issue 14, docs/global-planning.md): on in this suite; off = the paper.
recovery: {enabled: true}
