# The fixed-gait baseline of ANYmal B's experiments (Vitruvio's forward 0.36 m/s): every
# design walks the trajectory generator and inverse kinematics alone (no policy, nothing
# adapts), under the environment and gains the anymal_b policy was trained with, scored
# as the paper's files are (REPRODUCTION.md, "The fixed-gait baseline"):
#   legforge costmap paper/fixed-gait/anymal_b-flat.yaml --grid 9x9 \
#     --objectives torque,power,mcot --out ~/legforge-runs/fixed-gait/anymal_b-flat-seed0
robot:
  type: anymal_b
  kp_nm_rad: 300
  kd_nms_rad: 6
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: flat}
objective: {type: torque}
environment:
  preset: stride
  frequency_scale_hz: 0.3
  residual_scale_m: 0.1
  linear_tracking_k: 4.0
  yaw_tracking_k: 4.0
  swing_clearance_share: 0.12
  follow_ground: true
  relief_lift: 0.3
  relief_lift_max_share: 0.14
  terrain_scan: false
adaptation: {num_envs: 300}
evaluation:
  steps: 250
  commands:
    v_x_mps: [0.36, 0.36]
    v_y_mps: [0.0, 0.0]
    w_z_rad_s: [0.0, 0.0]
policy: generator
seed: 0
