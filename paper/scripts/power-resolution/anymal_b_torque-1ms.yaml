# paper/experiments/anymal_b_torque.yaml at a 1 ms physics step (robot.physics_step_s), for its map:
#   legforge costmap paper/scripts/power-resolution/anymal_b_torque-1ms.yaml --grid 5x5 --objectives torque,power,mcot
robot:
  type: anymal_b
  design:
  - type: thigh_length_scale
  - type: shank_length_scale
  physics_step_s: 0.001
terrain:
  type: flat
objective:
  type: torque
optimizer:
  type: cmaes
  generations: 30
  population: 35
  sigma: 0.3
adaptation:
  updates: 5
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
policy: anymal_b
seed: 0
