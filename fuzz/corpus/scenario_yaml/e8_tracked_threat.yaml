name: e8_tracked_threat
experiment: e8
labels: {threat: tracked}
seed: 1
vehicle: ../vehicles/omnicopter.yaml
world:
  moving_obstacles:
    - {kind: sphere, position: [8.65, 3.15, 1.55], velocity: [-0.9, -0.9, 0], radius_m: 0.25, start_time_s: 6.1}
path:
  spline: {control_points: [[0, 0, 1.5], [9, 0, 1.5]], step_m: 0.1, orientation: tangent_yaw}
planner:
  sampler: {samples: 1000}
perception:
  camera: true
  camera_params: {width_px: 80, height_px: 60, horizontal_fov_deg: 87, max_range_m: 6.0, rate_hz: 15}
  unknown: {ttl_s: 0.5}
threats: {source: tracker}
simulation: {timeout_s: 60}
randomization: {start_position_m: [0.1, 0.1, 0.05], start_yaw_deg: 5}
