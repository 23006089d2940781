seed: 0
policy: custom_quadruped-2d
adaptation:
  updates: 0
  steps_per_env: 50
  num_envs: 300
evaluation:
  steps: 250
  verify_updates: 5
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
  type: flat
objective:
  type: C_v
optimizer:
  generations: 30
  population: 35
  sigma: 0.3
  type: cmaes
