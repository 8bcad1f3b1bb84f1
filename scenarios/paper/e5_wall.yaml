# E5, first scenario (paper section III-D, Fig. 6): a wall defined in the STL map directly
# obstructs the global path. The wall (scenarios/worlds/wall.stl = `omnidwa make-world wall`:
# x in [3.9, 4.1], |y| <= 3, z in [0, 3]) is known to the planner; the straight path along +x
# at z = 1.5 m runs through it. Expected, as in the paper: the planner never commands a
# trajectory into the wall; the vehicle halts in front of it (outcome `stalled`), with no
# ground-truth contact. (In Gazebo the paper's wall had no collision properties; here the
# ground truth would end the trial as `collision` if the vehicle touched it.)
name: e5_wall
experiment: e5
labels: {obstacle: wall}
seed: 5
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/wall.stl]
path:
  spline:
    control_points: [[0, 0, 1.5], [4, 0, 1.5], [8, 0, 1.5]]
    step_m: 0.1
    orientation: fixed
planner:
  sampler: {kind: adaptive, samples: 5000}
  weights:
    standard: {goal: 40, path: 20, head: 30, look: 10, clear: 0, face: 0}
simulation:
  timeout_s: 40
supervisor:
  stall_time_s: 10
randomization:
  start_position_m: [0.2, 0.2, 0.1]
  start_yaw_deg: 5
