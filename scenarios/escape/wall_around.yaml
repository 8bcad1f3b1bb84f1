# Escape suite (issue 14, deliverable 4): a goal behind a wall reachable only AROUND it.
# worlds/wall_around.stl (make-world wall_around): under a ceiling at 2.8 m, a floor-to-ceiling
# wall at x = 5 from y = -4 (the world's edge) to y = 1.9: the only way is around its +y end.
# The path is the straight spline from start to goal: the point is that it is blocked (stall
# recovery, on below, detours around it; the *_plan.yaml variants give start and goal only).
name: escape_wall_around
seed: 27
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/wall_around.stl]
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
