# Safety suite (issue 13, deliverable 6): an unknown box CENTRED on the path in open space
# over a floor. The box (0.5 x 0.8 x 2.0 m, standing on the floor) is in the world, not in the
# map; the depth camera finds it and the planner switches to Agile weights (the shipped E6
# settings). Tests: no collision with what the camera has seen, attitude while skirting it
# (the floor is in the map: tilting into it is a collision), heading after passing it.
name: safety_open_box_centred
seed: 11
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/suite_floor.stl]
  unknown_boxes:
    - {center: [4.5, 0.0, 1.0], size: [0.5, 0.8, 2.0]}
path:
  spline: {control_points: [[0, 0, 1.5], [9.5, 0, 1.5]], step_m: 0.1, orientation: tangent_yaw}
planner:
  sampler: {samples: 1000}
  agile_trigger_radius_m: 3.0
  weights:
    agile: {goal: 40, path: 0, head: 0, look: 10, clear: 0.1, face: 10}
perception:
  camera: true
  camera_params: {width_px: 80, height_px: 60, max_range_m: 5.0, rate_hz: 15}
  unknown: {ttl_s: 2.0}
simulation: {timeout_s: 60}
supervisor: {stall_time_s: 10}
randomization: {start_position_m: [0.2, 0.2, 0.05], start_yaw_deg: 10, obstacle_position_m: [0.3, 0.15, 0]}
