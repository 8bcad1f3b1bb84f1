# E3 (paper section III-C, Fig. 4): 6D-DWA weight tuning. The curved global path-following
# task the weight grid search flies: an S-curve (a waypoint every 0.1 m, yaw along the
# tangent, roll +-10 deg) in an empty world. The weights below are only the starting point:
# `omnidwa sweep` replaces the swept ones, e.g.
#   omnidwa sweep scenarios/paper/e3_weight_tuning.yaml \
#     --grid 'goal=10:50:10,head=0:40:10,path=0:40:10,look=0:40:10' -n 3 --grading baseline
# and prints the top 2 % configurations averaged as relative weights (paper: w_goal ~37 %,
# w_head ~31 %). docs/experiments.md has the sharded version. 2,000 adaptive samples (not
# the 5,000 of E4) keep a sweep of hundreds of configurations affordable.
name: e3_weight_tuning
experiment: e3
labels: {}
seed: 3
vehicle: ../../vehicles/omnicopter.yaml
path:
  spline:
    control_points: [[0, 0, 1.5], [2.5, 1.2, 1.7], [5, -1.2, 1.3], [7.5, 0.8, 1.5], [9, 0, 1.5]]
    step_m: 0.1
    orientation: tangent_yaw
    roll_deg: [0, 10, -10, 10, 0]
planner:
  sampler: {kind: adaptive, samples: 2000, exploration_ratio: 0.5, focused_ratio: 0.25, boundary_ratio: 0.25, focused_sigma: 0.1}
  weights:
    standard: {goal: 40, path: 20, head: 30, look: 10, clear: 0, face: 0}
simulation:
  timeout_s: 60
supervisor:
  stall_time_s: 10
randomization:
  start_position_m: [0.1, 0.1, 0.05]
  start_yaw_deg: 5
