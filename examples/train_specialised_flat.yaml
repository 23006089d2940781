# A short real training on this machine (about 10 minutes on 2 cores): PPO on the
# nominal custom_quadruped design on flat ground. legforge train examples/train_specialised_flat.yaml
robot:
  type: custom_quadruped
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: flat}
objective: {type: C_v}
training:
  type: specialised
  iterations: 150
  num_envs: 512
  steps_per_env: 50
  checkpoint_every: 10
seed: 0
