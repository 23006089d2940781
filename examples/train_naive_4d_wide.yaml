# The naive twin of the 4-D meta-policy over the widened gear box (hip and knee gear both
# in [3, 10]; examples/train_reptile_4d_wide.yaml says why): the shipped
# custom_quadruped-4d-naive fine-tuned by plain PPO over the new box with the same
# samples as the meta-policy's stage (500 updates, 12.8M samples), the mean of the late
# checkpoints shipped.
#   legforge train examples/train_naive_4d_wide.yaml --out ~/legforge-runs/naive-4d-wide
robot:
  type: custom_quadruped
  kp_nm_rad: 300
  kd_nms_rad: 6
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
    - {type: hip_gear_ratio, low: 3.0, high: 10.0}
    - {type: knee_gear_ratio, low: 3.0, high: 10.0}
terrain: {type: flat}
objective: {type: C_v}
environment: {preset: stride, follow_ground: true, relief_lift: 0.75}
training:
  type: naive
  redraw: episode_end
  iterations: 500
  num_envs: 512
  steps_per_env: 50
  checkpoint_every: 10
  terrains:
    - {type: flat}
    - {type: hills}
    - {type: steps}
    - {type: steps}
  init_policy: custom_quadruped-4d-naive
seed: 0
