# Quickstart: the 2-D length design of custom_quadruped on flat ground, scored by C_v.
robot:
  type: custom_quadruped
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain:
  type: flat
objective:
  type: C_v
optimizer:
  type: cmaes
  generations: 3
  population: 6
  sigma: 0.3
adaptation:
  updates: 2
  steps_per_env: 24
  num_envs: 64
evaluation:
  num_envs: 64
  steps: 100
seed: 1
