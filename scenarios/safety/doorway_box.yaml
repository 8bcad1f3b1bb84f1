# Safety suite (issue 13, deliverable 6): an unknown box right behind a DOORWAY. The wall
# (x = 5, 0.25 thick, 3.2 tall) with a 1.8 x 2.5 m door on the path is in the map
# (worlds/doorway_centred.stl = make-world doorway); a 0.4 x 0.4 x 1.8 m box stands 1.5 m past
# the door, 0.25 m off the path, and is not in the map: the camera sees it only through the
# door. With ~0.28 m to spare on each side of the door, skirting the box may not swing the
# vehicle into the door frame.
name: safety_doorway_box
seed: 13
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/doorway_centred.stl]
  unknown_boxes:
    - {center: [6.6, 0.25, 0.9], size: [0.4, 0.4, 1.8]}
path:
  spline: {control_points: [[0, 0, 1.4], [10, 0, 1.4]], step_m: 0.1, orientation: tangent_yaw}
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
randomization: {start_position_m: [0.2, 0.15, 0.05], start_yaw_deg: 10, obstacle_position_m: [0.2, 0.1, 0]}
