# The 4-D meta-policy over the widened gear box (hip and knee gear both in [3, 10], which
# holds every 4-D optimum of the paper's Table III: hip 7.05-9.85, knee 3.0-3.8; the
# paper prints no box of its own). Starts from the shipped custom_quadruped-4d (trained
# over hip [3, 9], knee [4, 12]) and takes one stage of the relief recipe (34 Reptile
# outer updates, 12.75M samples, half its robots on steps); the policy is the mean of
# the late outer updates (`legforge average`), as in the shipped recipe.
#   legforge train examples/train_reptile_4d_wide.yaml --out ~/legforge-runs/reptile-4d-wide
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
  type: reptile
  iterations: 34
  num_envs: 300
  steps_per_env: 50
  checkpoint_every: 1
  meta_batch: 5
  inner_steps: 5
  inner_learning_rate: 0.0005
  terrains:
    - {type: flat}
    - {type: hills}
    - {type: steps}
    - {type: steps}
  init_policy: custom_quadruped-4d
seed: 0
