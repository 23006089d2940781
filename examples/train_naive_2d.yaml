# The naive policy `legforge compare` sets against the meta-policy: plain PPO, each
# environment's design drawn uniformly from [0.6, 1.4]^2 and redrawn every episode length,
# flat ground, about as many samples as custom_quadruped-2d-flat (64 minutes on 2 cores):
#   legforge train examples/train_naive_2d.yaml --out ~/legforge-runs/naive-2d
robot:
  type: custom_quadruped
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: flat}
objective: {type: C_v}
training:
  type: naive
  iterations: 800
  num_envs: 512
  steps_per_env: 50
  checkpoint_every: 10
seed: 0
