# Escape suite (issue 14, deliverable 4): poles_grazing.yaml with a START AND GOAL ONLY: the global
# path is planned when the scenario is loaded (path.plan: BIT* over the known map, seeded with
# the scenario's seed, docs/global-planning.md), and stall recovery is on.
name: escape_poles_grazing_plan
seed: 25
vehicle: ../../vehicles/omnicopter.yaml
world:
  known_meshes: [../worlds/poles_grazing.stl]
path:
  plan: {start: {position: [0, 0, 1.5]}, goal: {position: [10.5, 0, 1.5]}, planner: bitstar, time_s: 1.0}
planner:
  sampler: {kind: adaptive, samples: 5000}
  weights:
    standard: {goal: 40, path: 20, head: 30, look: 10, clear: 0, face: 0}
simulation: {timeout_s: 60}
supervisor: {stall_time_s: 10}
randomization: {start_position_m: [0.2, 0.2, 0.1], start_yaw_deg: 5}
recovery: {enabled: true}
