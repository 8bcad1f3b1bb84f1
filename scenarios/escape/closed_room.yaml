# Escape suite (issue 14, deliverable 4): an UNREACHABLE goal inside a CLOSED ROOM.
# worlds/closed_room.stl (make-world closed_room): a closed 2.6 x 2.6 x 2.8 m shell (inner x in
# [7, 9.6], 0.2 m walls) on a floor; the goal (8.3, 0, 1.5) is inside it. It must end
# `blocked` (stall recovery finds no way in), never a timeout or a collision.
# The path is the straight spline from start to goal: the point is that it is blocked (stall
# recovery, on below, detours around it; the *_plan.yaml variants give start and goal only).
name: escape_closed_room
seed: 28
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/closed_room.stl]
path:
  spline: {control_points: [[0, 0, 1.5], [8.3, 0, 1.5]], step_m: 0.1, orientation: tangent_yaw}
planner:
  sampler: {kind: adaptive, samples: 5000}
  weights:
    standard: {goal: 40, path: 20, head: 30, look: 10, clear: 0, face: 0}
simulation: {timeout_s: 60}
supervisor: {stall_time_s: 10}
randomization: {start_position_m: [0.2, 0.2, 0.1], start_yaw_deg: 5}
# Stall recovery (issue 14, docs/global-planning.md): on in this suite; off = the paper.
recovery: {enabled: true}
