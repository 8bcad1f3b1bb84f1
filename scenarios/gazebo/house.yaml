# A Gazebo world flown as it is: omnidwa reads house.sdf (SDFormat, libsdformat 12), maps every
# model's collisions (boxes, the nested end walls, the cylinder pillar, the included shelf with
# its COLLADA crate, the ground plane clipped to 16 m) and flies through both doors around the
# pillar. `omnidwa check-path scenarios/gazebo/house.yaml` checks the path first. docs/maps.md.
name: gazebo_house
experiment: demo
seed: 3
vehicle: ../../vehicles/omnicopter.yaml
world:
  sdf:
    file: house.sdf
    model_paths: [models]   # model://omnidwa_shelf
    plane_size_m: 16
path:
  spline:
    control_points: [[0, 0, 1.5], [2, 0, 1.5], [4, 0.6, 1.5], [6, 1.1, 1.5], [8, 0.6, 1.5], [10, 0, 1.5], [12, 0, 1.5]]
    step_m: 0.1
    orientation: tangent_yaw
planner:
  sampler: {kind: adaptive, samples: 1000}
  weights:
    standard: {goal: 40, path: 20, head: 30, look: 10, clear: 0, face: 0}
map:
  spacing_m: 0.05
  voxel_size_m: 0.1
simulation:
  timeout_s: 60
