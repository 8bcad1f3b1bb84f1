# Safety suite (issue 13, deliverable 6): a threat that STOPS in front of the vehicle.
# LIMITATION: the scenario format cannot stop a moving obstacle: MovingObstacleSpec is one
# constant velocity from start_time_s (before it the object waits at `position`). The closest
# thing it allows: a sphere that waits beside the path (objects wait at `position` until
# start_time_s), then comes in from the side just fast enough to be a threat for the tracker
# (0.6 m/s > its 0.5 m/s threat speed), timed to be on the path ~1.5 m ahead of the vehicle
# (which flies ~0.5 m/s here) and to cross it slowly: ~2 s inside the vehicle's 0.6 m band
# around the path, then it drifts on to -y instead of staying. A true stop (velocity -> 0 on
# the path) needs a piecewise motion in the simulator; see docs/safety-suites.md.
# Camera + tracker as e8_tracked_threat (no ground-truth messages), floor in the map.
name: safety_threat_stops
seed: 18
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/suite_floor.stl]
  moving_obstacles:
    - {kind: sphere, position: [6.0, 2.4, 1.5], velocity: [0, -0.6, 0], radius_m: 0.3, start_time_s: 6.0}
path:
  spline: {control_points: [[0, 0, 1.5], [10, 0, 1.5]], step_m: 0.1, orientation: tangent_yaw}
planner:
  sampler: {samples: 1000}
  agile_trigger_radius_m: 3.0
  weights:
    agile: {goal: 40, path: 0, head: 0, look: 10, clear: 0.1, face: 10}
perception:
  camera: true
  camera_params: {width_px: 80, height_px: 60, horizontal_fov_deg: 87, max_range_m: 6.0, rate_hz: 15}
  unknown: {ttl_s: 0.5}
threats: {source: tracker}
simulation: {timeout_s: 60}
supervisor: {stall_time_s: 10}
randomization: {start_position_m: [0.1, 0.1, 0.05], start_yaw_deg: 5, obstacle_position_m: [0.3, 0.2, 0.05]}
