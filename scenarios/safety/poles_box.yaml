# Safety suite (issue 13, deliverable 6): a POLE FOREST with an unknown box. worlds/poles.stl
# (make-world poles): 4 x 4 square 0.2 m poles, rows at x ~ 3, 4.7, 6.4, 8.1, columns at
# y ~ +-1.05, +-3.15 (seeded jitter +-0.15 m), 3.5 m tall, on a floor, in the map. The path
# runs between the middle columns; an unknown 0.4 x 0.4 x 2 m box between rows 3 and 4
# (x = 7.25) blocks that lane (0.7 m left on each side): the vehicle must change lanes
# between poles it can see and a box it has only seen.
name: safety_poles_box
seed: 16
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/poles.stl]
  unknown_boxes:
    - {center: [7.25, 0.0, 1.0], size: [0.4, 0.4, 2.0]}
path:
  spline: {control_points: [[0, 0, 1.5], [10.5, 0, 1.5]], step_m: 0.1, orientation: tangent_yaw}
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
randomization: {start_position_m: [0.2, 0.15, 0.05], start_yaw_deg: 10, obstacle_position_m: [0.2, 0.15, 0]}
