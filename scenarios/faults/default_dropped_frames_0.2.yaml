# Issue 15 fault scenario: scenarios/default.yaml (default) with 20 % of the depth frames lost.
# Generated from scenarios/default.yaml plus the block(s) at the end; the shipped defaults otherwise
# (the planner's answers: robustness.*, perception.unknown.confirm_frames; docs/reliability.md).
# The depth camera is on (perception.camera: true): the fault acts on its frames.
name: faults_default_dropped_frames_0.2
experiment: faults
labels: {base: default, fault: dropped_frames_0.2}
seed: 1
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/default.stl]
path:
  spline:
    control_points: [[1, 0, 1.5], [4, 0.85, 1.5], [7, -0.15, 1.5], [10, -0.05, 1.5], [12, 0, 1.5]]
    step_m: 0.1
    orientation: tangent_yaw
    roll_deg: [0, 15, -15, 15, 0]
planner:
  sampler: {kind: adaptive, samples: 5000}
  weights:
    standard: {goal: 40, path: 20, head: 30, look: 10, clear: 0, face: 0}
map:
  spacing_m: 0.05
  voxel_size_m: 0.1
simulation:
  timeout_s: 120
perception:
  camera: true
  # phantom rejection over 2 frames, as the faults table was measured (docs/reliability.md)
  unknown: {confirm_frames: 2}
faults:
  camera: {drop_fraction: 0.2}
