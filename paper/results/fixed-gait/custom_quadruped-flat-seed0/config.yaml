seed: 0
policy: generator
environment:
  preset: stride
  frequency_scale_hz: 0.3
  residual_scale_m: 0.1
  linear_tracking_k: 4.0
  yaw_tracking_k: 4.0
  stride: true
  swing_clearance_share: 0.12
  follow_ground: true
  relief_lift: 0.75
  relief_lift_max_share: 0.14
  terrain_scan: false
adaptation:
  updates: 0
  steps_per_env: 50
  num_envs: 300
  learning_rate: 0.0005
  precision: fp32
  batched: auto
  parameters: all
evaluation:
  steps: 250
  commands:
    v_x_mps:
    - -1.0
    - 1.0
    v_y_mps:
    - -0.5
    - 0.5
    w_z_rad_s:
    - -1.0
    - 1.0
    resample_s: 5.0
  verify_seeds: 8
  runners_up: 1
  verify_updates: 0
  foot_friction:
  - 0.5
  - 1.25
  max_fall_rate: 0.1
compare:
  meta: null
  naive: null
  specialised: []
  grid: 5
  designs: null
  episodes: 50
  seconds: 20.0
  seeds: 1
robot:
  pd_gains: fixed
  kp_nm_rad: 300.0
  kd_nms_rad: 6.0
  motor_torque_scale: 1.0
  motor_speed_scale: 1.0
  rotor_inertia_scale: 1.0
  physics_step_s: 0.005
  type: custom_quadruped
  design:
  - low: 0.6
    high: 1.4
    nominal: 1.0
    choices: null
    mass_exponent: 1.0
    type: thigh_length_scale
    name: thigh_length_scale
  - low: 0.6
    high: 1.4
    nominal: 1.0
    choices: null
    mass_exponent: 1.0
    type: shank_length_scale
    name: shank_length_scale
terrain:
  preset: null
  difficulty: 0.5
  type: flat
objective:
  type: C_v
optimizer:
  generations: 30
  population: 35
  sigma: 0.3
  type: cmaes
executor:
  type: local
backend:
  type: mujoco_batch
constraints: []
training:
  meta_batch: 5
  inner_steps: 1
  inner_learning_rate: 0.0005
  outer_step: 1.0
  design_sampling: uniform
  replay_buffer: 32
  replay_probability: 0.5
  replay_temperature: 0.3
  task_episodes: reset
  redraw_every: 4
  type: fomaml
  iterations: 2000
  num_envs: 1000
  steps_per_env: 50
  learning_rate: 0.0005
  gamma: 0.993
  lam: 0.95
  clip_param: 0.2
  entropy_coef: 0.0
  num_mini_batches: 10
  num_learning_epochs: 5
  hidden_dims:
  - 256
  - 128
  - 64
  init_noise_std: 1.0
  schedule: fixed
  desired_kl: 0.01
  clip_value_loss: true
  fall_demotes: false
  random_episode_starts: false
  precision: fp32
  commands:
    v_x_mps:
    - -1.0
    - 1.0
    v_y_mps:
    - -0.5
    - 0.5
    w_z_rad_s:
    - -1.0
    - 1.0
    resample_s: 5.0
  checkpoint_every: 50
  init_policy: null
  device: auto
  terrains: null
