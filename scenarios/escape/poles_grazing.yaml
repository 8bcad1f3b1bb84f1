# Escape suite (issue 14, deliverable 4): a POLE FOREST whose straight path GRAZES poles.
# worlds/poles_grazing.stl (make-world poles --cols 5 --spacing 1.7 1.9 --y-offset 0.15
# --jitter 0): 4 rows (x = 3, 4.7, 6.4, 8.1) x 5 columns of 0.2 m poles, the middle column
# at y = 0.15: the path passes 0.05 m from four pole faces; lanes between columns are 1.7 m.
# The path is the straight spline from start to goal: the point is that it is blocked (stall
# recovery, on below, detours around it; the *_plan.yaml variants give start and goal only).
name: escape_poles_grazing
seed: 25
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/poles_grazing.stl]
path:
  spline: {control_points: [[0, 0, 1.5], [10.5, 0, 1.5]], step_m: 0.1, orientation: tangent_yaw}
planner:
  sampler: {kind: adaptive, samples: 5000}
  weights:
    standard: {goal: 40, path: 20, head: 30, look: 10, clear: 0, face: 0}
simulation: {timeout_s: 60}
supervisor: {stall_time_s: 10}
randomization: {start_position_m: [0.2, 0.2, 0.1], start_yaw_deg: 5}
# Stall recovery (issue 14, docs/global-planning.md): on in this suite; off = the paper.
recovery: {enabled: true}
