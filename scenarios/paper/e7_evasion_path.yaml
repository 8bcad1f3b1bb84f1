# E7 (paper III-F), scenario (d): a threat during path following, then resume. A sphere
# crosses the path from the side at 1.5 m/s; the supervisor pre-empts the 6D-DWA, evades,
# and hands control back to the 6D-DWA, which resumes the path to its end.
name: e7_evasion_path
experiment: e7
labels: {case: path}
seed: 1
vehicle: ../../vehicles/omnicopter.yaml
world:
  moving_obstacles:
    - {kind: sphere, position: [4.6, 5.0, 1.6], velocity: [0, -1.5, 0], radius_m: 0.25, start_time_s: 5.8}
path:
  spline: {control_points: [[0, 0, 1.5], [4, 0.5, 1.6], [9, 0, 1.5]], step_m: 0.1, orientation: tangent_yaw}
planner:
  sampler: {samples: 1000}
threats: {source: artificial, latency_s: 0.1, position_noise_m: 0.02, velocity_noise_mps: 0.05}
simulation: {timeout_s: 60}
randomization: {start_position_m: [0.1, 0.1, 0.05], start_yaw_deg: 5}
