# The shipped custom_quadruped-2d meta-policy, a meta-fine-tune for the fair
# comparison (examples/compare_2d.yaml): Reptile over the 2-D length space on
# flat ground, hills and steps, whose inner loop is exactly the scoring's adaptation
# (K = U = 5 PPO updates of T = 50 steps on N = 300 robots, a fresh Adam at 5e-4), started
# from the naive terrain run half-way (its model_350, 25.6M + 8.96M samples) and trained for
# the samples the naive run took from there to its end (24 outer updates x 375,000 =
# 9.0M), so that it and custom_quadruped-2d-naive have equal samples (MODELS.md):
#   legforge train examples/train_reptile_2d.yaml --out ~/legforge-runs/reptile-2d
# (training.init_policy: that run folder is made by examples/train_naive_2d_terrain.yaml;
# --init-policy custom_quadruped-2d-naive instead starts from the shipped naive policy's
# end, and the two no longer have equal samples). About 20 minutes on 2 cores.
robot:
  type: custom_quadruped
  kp_nm_rad: 300
  kd_nms_rad: 6
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: flat}
objective: {type: C_v}
environment: {preset: stride}
training:
  type: reptile
  iterations: 24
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
  init_policy: ~/legforge-runs/naive-2d-terrain/checkpoints/model_350.pt  # the naive run half-way
seed: 0
