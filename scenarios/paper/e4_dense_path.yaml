# E4 (paper section III-C, end): dense-waypoint global path following in an empty world.
# An RRT*-like path: a waypoint every 0.1 m along a 3-D curve with yaw along the tangent and
# a roll profile; paper baseline weights (40/20/30/10), adaptive sampling (0.5/0.25/0.25,
# sigma 0.1). Paper: mean cross-track < 0.1 m, heading ~13 deg, look-ahead ~10 deg.
name: e4_dense_path
experiment: e4
labels: {path: dense}
seed: 4
vehicle: ../../vehicles/omnicopter.yaml
path:
  spline:
    control_points: [[0, 0, 1.5], [3, 1.5, 1.8], [6, -1.0, 1.5], [9, 1.0, 1.2], [12, 0, 1.5]]
    step_m: 0.1
    orientation: tangent_yaw
    roll_deg: [0, 10, -10, 10, 0]
planner:
  sampler: {kind: adaptive, samples: 5000, exploration_ratio: 0.5, focused_ratio: 0.25, boundary_ratio: 0.25, focused_sigma: 0.1}
  weights:
    standard: {goal: 40, path: 20, head: 30, look: 10, clear: 0, face: 0}
simulation:
  timeout_s: 120
