# Safety suite (issue 13, deliverable 6): a moving threat in a CORRIDOR WITH A CEILING,
# crossing the vehicle's way TWICE. worlds/corridor.stl (make-world corridor): straight, 2.8 m
# wide, 2.6 m high, floor, ceiling and walls in the map. A moving obstacle has one constant
# velocity (MovingObstacleSpec), so the two crossings are two passes: a sphere head-on 0.2 m
# below the path (the optimal evasion direction points up, at the ceiling) and, 4 s later, a
# second sphere coming in diagonally from ahead and below (a second evasion right after the
# first, under the same ceiling). Threat messages from ground truth (the E7 source, latency
# and noise as e7_evasion_path); camera on, so the spheres also enter O_u.
name: safety_corridor_threat_twice
seed: 17
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/corridor.stl]
  moving_obstacles:
    - {kind: sphere, position: [10.5, 0.1, 1.1], velocity: [-2.0, 0, 0], radius_m: 0.25, start_time_s: 3.0}
    - {kind: sphere, position: [10.5, -0.9, 0.7], velocity: [-1.8, 0.25, 0.15], radius_m: 0.25, start_time_s: 7.0}
path:
  spline: {control_points: [[0, 0, 1.3], [10, 0, 1.3]], step_m: 0.1, orientation: tangent_yaw}
planner:
  sampler: {samples: 1000}
perception:
  camera: true
  camera_params: {width_px: 80, height_px: 60, max_range_m: 5.0, rate_hz: 15}
  unknown: {ttl_s: 2.0}
threats: {source: artificial, latency_s: 0.1, position_noise_m: 0.02, velocity_noise_mps: 0.05}
simulation: {timeout_s: 60}
supervisor: {stall_time_s: 10}
randomization: {start_position_m: [0.1, 0.1, 0.05], start_yaw_deg: 5, obstacle_position_m: [0.3, 0.1, 0.05]}
