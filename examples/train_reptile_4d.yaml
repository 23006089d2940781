# The custom_quadruped-4d meta-policy: Reptile over the 4-D space of thigh and
# shank scale and hip and knee gear ratios on flat ground, hills and steps, whose inner loop
# is exactly the scoring's adaptation (K = U = 5 PPO updates of T = 50 steps on N = 300
# robots, a fresh Adam at 5e-4), started from the naive 4-D run half-way (its model_300)
# and trained for the samples that run took from there to its end (20 outer updates x
# 375,000 = 7.5M against 300 x 25,600 = 7.68M), so that it and custom_quadruped-4d-naive
# have about equal samples (MODELS.md):
#   legforge train examples/train_reptile_4d.yaml --out ~/legforge-runs/reptile-4d
# (that run folder is made by examples/train_naive_4d_terrain.yaml). About 17 minutes on
# 2 cores.
robot:
  type: custom_quadruped
  kp_nm_rad: 300
  kd_nms_rad: 6
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
    - type: hip_gear_ratio
    - type: knee_gear_ratio
terrain: {type: flat}
objective: {type: C_v}
environment: {preset: stride}
training:
  type: reptile
  iterations: 20
  num_envs: 300
  steps_per_env: 50
  checkpoint_every: 2
  meta_batch: 5
  inner_steps: 5
  inner_learning_rate: 0.0005
  terrains:
    - {type: flat}
    - {type: hills}
    - {type: steps}
  init_policy: ~/legforge-runs/naive-4d-terrain/checkpoints/model_300.pt  # the naive run half-way
seed: 0
