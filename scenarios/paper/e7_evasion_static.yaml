# E7 (paper III-F), scenario (c): a threat whose FIRST evasion candidate is blocked by a
# static wall. The vehicle flies along +x beside a wall (face at y = +1.0, in the STL map). A
# sphere comes head-on along -x, 0.3 m above the path: e_opt = (v_msg x r)/|v_msg x r| points
# to +y, into the wall, so the static check rejects it and a rotated candidate is flown.
name: e7_evasion_static
experiment: e7
labels: {case: static}
seed: 1
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/side_wall.stl]
  moving_obstacles:
    - {kind: sphere, position: [9, 0, 1.8], velocity: [-2, 0, 0], radius_m: 0.2, start_time_s: 2.0}
path:
  spline: {control_points: [[0, 0, 1.5], [10, 0, 1.5]], step_m: 0.1, orientation: tangent_yaw}
planner:
  sampler: {samples: 1000}
threats: {source: artificial, latency_s: 0.1}
evasion: {t_cpa_threshold_s: 2.0, candidate_step_deg: 45, evasion_speed_mps: 1.0, evasion_duration_s: 1.0}
simulation: {timeout_s: 60}
randomization: {start_position_m: [0.1, 0.05, 0.05], start_yaw_deg: 5}
