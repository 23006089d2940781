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
  relief_lift: 0.3
  relief_lift_max_share: 0.14
  terrain_scan: false
adaptation:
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
robot:
  kp_nm_rad: 300.0
  kd_nms_rad: 6.0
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
  type: torque
