# Safety suite (issue 13, deliverable 6): an unknown box OFF-CENTRE (-0.35 m) in open space
# over a floor: it covers y in [-0.6, -0.1], so the path itself passes 0.1 m from its face and
# the vehicle (inflated sphere model ~0.62 m) must leave the path towards +y. Agile/E6
# settings, camera on.
name: safety_open_box_offcentre
seed: 12
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/suite_floor.stl]
  unknown_boxes:
    - {center: [4.5, -0.35, 1.0], size: [0.5, 0.5, 2.0]}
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
randomization: {start_position_m: [0.2, 0.2, 0.05], start_yaw_deg: 10, obstacle_position_m: [0.3, 0.1, 0]}
