# Escape suite (issue 14, deliverable 4): a U-SHAPED TRAP open towards the start.
# worlds/u_trap.stl (make-world u_trap): back wall across the path at x = 5.5, arms from
# x = 3.3 along both sides (inner width 2.6 m), 3 m tall on a floor: the path runs into the
# U; the way out is back and around (or over, 3 m up).
# The path is the straight spline from start to goal: the point is that it is blocked (stall
# recovery, on below, detours around it; the *_plan.yaml variants give start and goal only).
name: escape_u_trap
seed: 26
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/u_trap.stl]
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
