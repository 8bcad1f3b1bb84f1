# Escape suite (issue 14, deliverable 4): the box of box_centred.yaml (0.7 x 0.9 x 3 m at
# x = 4.5 on the path) UNKNOWN: in the world, not in the map (only the floor is); the camera
# finds it and the planner switches to Agile weights (the shipped E6 settings).
# The path is the straight spline from start to goal: the point is that it is blocked (stall
# recovery, on below, detours around it; the *_plan.yaml variants give start and goal only).
name: escape_box_centred_unknown
seed: 29
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/suite_floor.stl]
  unknown_boxes:
    - {center: [4.5, 0.0, 1.5], size: [0.7, 0.9, 3.0]}
path:
  spline: {control_points: [[0, 0, 1.5], [9, 0, 1.5]], step_m: 0.1, orientation: tangent_yaw}
planner:
  sampler: {samples: 1000}
  agile_trigger_radius_m: 3.0
  weights:
    agile: {goal: 40, path: 0, head: 0, look: 10, clear: 0.1, face: 10}
perception:
  camera: true
  camera_params: {width_px: 80, height_px: 60, max_range_m: 5.0, rate_hz: 15}
  # raycast memory (issue 13): O_u keeps the box's sides while the detour has them out of view
  # (with ttl the sides expire and the DWA cuts the corner into the box: 1/10 succeeded).
  unknown: {ttl_s: 2.0, memory: raycast}
simulation: {timeout_s: 60}
supervisor: {stall_time_s: 10}
randomization: {start_position_m: [0.2, 0.2, 0.05], start_yaw_deg: 10, obstacle_position_m: [0.2, 0.1, 0]}
# Stall recovery (issue 14, docs/global-planning.md): on in this suite; off = the paper.
recovery: {enabled: true}
