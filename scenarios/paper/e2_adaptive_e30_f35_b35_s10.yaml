# E2 (paper section III-B, Fig. 3): velocity sampling evaluation, e_r varied: 0.3.
# One file per sampling configuration (scenarios/paper/e2_*.yaml); everything but
# `planner.sampler` is the same in all of them: a curved 3-D path (a waypoint every 0.1 m,
# yaw along the tangent, roll +-10 deg) in an empty world, the paper's baseline weights.
# The adaptive configurations use 1,000 samples: the paper compares them with random
# sampling at 1,000 (all adaptive ones better) and at 5,000 (e_r 0.5, sigma 0.1 on par).
# Compare mean cross-track and heading errors: `omnidwa trials FILE -n N` (scripts/paper.sh).
name: e2_adaptive_e30_f35_b35_s10
experiment: e2
labels: {sampler: adaptive}
seed: 2
vehicle: ../../vehicles/omnicopter.yaml
path:
  spline:
    control_points: [[0, 0, 1.5], [2.5, 1.5, 1.8], [5, -1.0, 1.4], [7.5, 1.2, 1.6], [10, 0, 1.5]]
    step_m: 0.1
    orientation: tangent_yaw
    roll_deg: [0, 10, -10, 10, 0]
planner:
  sampler: {kind: adaptive, samples: 1000, exploration_ratio: 0.3, focused_ratio: 0.35, boundary_ratio: 0.35, focused_sigma: 0.1}
  weights:
    standard: {goal: 40, path: 20, head: 30, look: 10, clear: 0, face: 0}
simulation:
  timeout_s: 90
randomization:
  start_position_m: [0.1, 0.1, 0.05]
  start_yaw_deg: 5
