# E6 (paper III-E), scenario (a): an unknown cuboid BESIDE the path (off-centre). The box is
# in the world but not in the planner's map; the depth camera finds it, O_u becomes non-empty
# and the planner switches to Agile weights (eq. 9): w_path = 0, w_clear = 0.1 (our O_u holds ~10x the points per obstacle of the paper's, see docs/evasion.md), w_head = 0
# (the paper's best: 79.3 % success), w_face = 10.
# With the paper's w_clear 1 (and 2, 5) every trial stalls in front of the box; scripts/paper.sh
# flies copies of this file with the paper's Agile weights beside it (docs/experiments.md, E6).
name: e6_offcentre
experiment: e6
labels: {geometry: offcentre}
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
  unknown: {ttl_s: 2.0}
simulation: {timeout_s: 60}
supervisor: {stall_time_s: 10}
randomization: {start_position_m: [0.2, 0.2, 0.05], start_yaw_deg: 10, obstacle_position_m: [0.2, 0.1, 0]}
