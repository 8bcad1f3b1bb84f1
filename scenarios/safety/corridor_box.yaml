# Safety suite (issue 13, deliverable 6): an unknown box in a CORRIDOR UNDER A CEILING that
# turns a corner. worlds/corridor_corner.stl (make-world corridor --turn 6): 2.8 m wide,
# 2.6 m high, along +x to x = 11, then left along +y; floor, ceiling and walls in the map.
# An unknown 0.4 x 0.5 x 1.6 m box in the first leg covers y in [0.05, 0.55]: the way past is
# the 1.45 m on its -y side (the vehicle's inflated model is ~1.24 m across), not over it
# (1.0 m under the ceiling). Tests tilt under a ceiling, memory of the box while turning.
name: safety_corridor_box
seed: 15
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/corridor_corner.stl]
  unknown_boxes:
    - {center: [6.0, 0.3, 0.8], size: [0.4, 0.5, 1.6]}
path:
  spline:
    control_points: [[0, 0, 1.3], [8.5, 0, 1.3], [10.4, 0.6, 1.3], [11, 2.5, 1.3], [11, 5, 1.3]]
    step_m: 0.1
    orientation: tangent_yaw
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
randomization: {start_position_m: [0.2, 0.15, 0.05], start_yaw_deg: 10, obstacle_position_m: [0.3, 0.05, 0]}
