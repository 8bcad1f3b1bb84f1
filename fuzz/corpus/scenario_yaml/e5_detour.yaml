name: e5_detour
experiment: e5
labels: {obstacle: detour}
seed: 5
vehicle: ../vehicles/omnicopter.yaml
world:
  known_meshes: [worlds/box_offset.stl]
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
