# E5, third scenario (paper section III-D, Fig. 8): two 1.3 m slot gaps misaligned with the
# path, with heading weight w_head = 5 (lowered further).
# World: scenarios/worlds/gaps.stl (`omnidwa make-world gaps`): walls at x = 3 and x = 7, each
# with one 1.3 x 0.75 m slot centred on (y 0, z 1.5), its long side rotated 45 deg (first
# wall) and 90 deg (second wall, vertical) about +x. The path runs straight along +x at
# z = 1.5 m through both slot centres with LEVEL orientation (identity), so the vehicle (its
# inflated sphere model is ~1.15 m wide and ~0.68 m tall seen along x) must roll away from
# the path's orientation to fit through. Paper: every configuration passed the 45 deg gap;
# with the baseline w_head = 30 the vehicle halted before the 90 deg gap; lowering w_head let
# it pass. e5_gaps_head30/10/5.yaml differ only in w_head (and the name).
# horizon_s 2 (default 1): the vehicle must already be rolled when its front reaches the
# wall, and the dynamic window lets the roll rate grow by only 1.5 rad/s^2 x 0.2 s = 0.3 rad/s
# per cycle; with a 1 s horizon no rollout rolls far enough to reach the slot, so nothing in
# J rewards starting to roll and every w_head halts before the first gap (measured). The
# longer horizon needs the larger local map (local_radius_m 5.5, validated).
# What we measured (seed 5, one run each): w_head 30 halts before the 45 deg gap; w_head 10
# passes it and halts before the 90 deg gap (the paper's baseline behaviour); w_head 5
# passes both. w_head 0 or 2 also pass both walls but never re-level at the end, so they
# stall at the goal (the goal needs the orientation within goal_tolerance_deg).
name: e5_gaps_head5
experiment: e5
labels: {obstacle: gaps}
seed: 5
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/gaps.stl]
path:
  spline:
    control_points: [[0, 0, 1.5], [5, 0, 1.5], [10, 0, 1.5]]
    step_m: 0.1
    orientation: fixed
planner:
  horizon_s: 2.0
  sampler: {kind: adaptive, samples: 5000}
  weights:
    standard: {goal: 40, path: 20, head: 5, look: 10, clear: 0, face: 0}
map:
  local_radius_m: 5.5
simulation:
  timeout_s: 90
supervisor:
  stall_time_s: 15
randomization:
  start_position_m: [0.1, 0.1, 0.05]
  start_yaw_deg: 3
