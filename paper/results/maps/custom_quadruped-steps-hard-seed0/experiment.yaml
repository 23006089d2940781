seed: 0
policy: custom_quadruped-2d-relief
adaptation:
  updates: 5
  steps_per_env: 50
  num_envs: 300
evaluation:
  steps: 250
robot:
  type: custom_quadruped
  design:
  - low: 0.6
    high: 1.4
    nominal: 1.0
    type: thigh_length_scale
    name: thigh_length_scale
  - low: 0.6
    high: 1.4
    nominal: 1.0
    type: shank_length_scale
    name: shank_length_scale
terrain:
  preset: hard
  type: steps
objective:
  type: C_v
optimizer:
  generations: 30
  population: 35
  sigma: 0.3
  type: cmaes
