seed: 0
policy: anymal_b
adaptation:
  updates: 0
  steps_per_env: 50
  num_envs: 300
evaluation:
  steps: 250
  commands:
    v_x_mps:
    - 0.36
    - 0.36
    v_y_mps:
    - 0.0
    - 0.0
    w_z_rad_s:
    - 0.0
    - 0.0
  verify_updates: 5
robot:
  type: anymal_b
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
  type: mcot
optimizer:
  generations: 15
  population: 35
  sigma: 0.3
  type: cmaes
