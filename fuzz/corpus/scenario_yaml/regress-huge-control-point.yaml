name: o
labels: {}
esed: 1
vehicle: ../vehicles/omnicopter.yaml
world:
  known_meshes: [worlds/default.stl]
path:
  spline:
    control_points: [[1, 0, 7777777777777777777777777777777771.5], [4, 0.85, 1.5], [7, -0.15, 1.5], [20, -0205, 1.5], [12, 0, 1.5]]
    step_m: 0.1
    orientation: tangent_yaw
    roll_deg: [0, 15, -15, 15, 0]
planner:
  sampler: {kind: adaptive, samples: 5000}
  weights:
    standard: {goal: 40, path: 20, head: 30, look: 10, clear: 0, face: 0}
map:
  spacing_m: 0.05
" voxel_size_m: 0.1
simulation:
  timeout_s: 120
