# Issue 15 fault scenario: scenarios/paper/e6_offcentre.yaml (e6_offcentre) with command latency 0.4 s (the issue: 6 of 6 collided).
# Generated from scenarios/paper/e6_offcentre.yaml plus the block(s) at the end; the shipped defaults otherwise
# (the planner's answers: robustness.*, perception.unknown.confirm_frames; docs/reliability.md).
name: faults_e6_offcentre_latency_0.4
experiment: faults
labels: {base: e6_offcentre, fault: latency_0.4}
seed: 1
vehicle: ../../vehicles/omnicopter.yaml
world:
  unknown_boxes:
    - {center: [5.0, 0.35, 1.5], size: [0.6, 0.6, 3.0]}
path:
  spline: {control_points: [[0, 0, 1.5], [10, 0, 1.5]], step_m: 0.1, orientation: tangent_yaw}
planner:
  sampler: {samples: 1000}
  agile_trigger_radius_m: 3.0
  weights:
    agile: {goal: 40, path: 0, head: 0, look: 10, clear: 0.1, face: 10}
perception:
  camera: true
  camera_params: {width_px: 80, height_px: 60, max_range_m: 5.0, rate_hz: 15}
  # phantom rejection over 2 frames, as the faults table was measured (docs/reliability.md)
  unknown: {ttl_s: 2.0, confirm_frames: 2}
simulation:
  timeout_s: 60
  latency: {mode: fixed, fixed_s: 0.4}
supervisor: {stall_time_s: 10}
randomization: {start_position_m: [0.2, 0.2, 0.05], start_yaw_deg: 10, obstacle_position_m: [0.2, 0.1, 0]}
