# The anymal_b meta-policy's first stage: Reptile over ANYmal B's thigh and shank scale on
# flat ground, hills and steps, whose inner loop is exactly the scoring's adaptation
# (K = U = 5 PPO updates of T = 50 steps on N = 300 robots, a fresh Adam at 5e-4), started
# from the naive ANYmal B run at its model_210 and trained for about the samples that run
# took from there to its end (16 outer updates x 375,000 = 6.0M against 240 x 25,600 =
# 6.14M), so that it and anymal_b-naive have about equal samples (MODELS.md):
#   legforge train examples/train_reptile_anymal_b.yaml --out ~/legforge-runs/reptile-anymal-b
# (that run folder is made by examples/train_naive_anymal_b_terrain.yaml). About 15
# minutes on 2 cores.
robot:
  type: anymal_b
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
  iterations: 16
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
  init_policy: ~/legforge-runs/naive-anymal-b/checkpoints/model_210.pt  # the naive run half-way
seed: 0
