seed: 0
policy: custom_quadruped-4d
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
  - low: 3.0
    high: 9.0
    nominal: 5.6
    type: hip_gear_ratio
    name: hip_gear_ratio
  - low: 4.0
    high: 12.0
    nominal: 8.0
    type: knee_gear_ratio
    name: knee_gear_ratio
terrain:
  type: flat
objective:
  type: C_p
optimizer:
  generations: 15
  population: 35
  sigma: 0.3
  type: cmaes
