# The shipped custom_quadruped-4d meta-policy: first-order MAML (M = 5) over the 4-D space
# of thigh and shank scale [0.6, 1.4] and hip and knee gear ratio, on flat ground, hills
# and steps mixed, fine-tuned from the 2-D meta-policy custom_quadruped-2d (the networks do
# not see the design, so a 2-D policy starts a 4-D run). Hours on 2 cores:
#   legforge train examples/train_meta_4d.yaml --out ~/legforge-runs/meta-4d
#   legforge train examples/train_meta_4d.yaml --resume ~/legforge-runs/meta-4d
robot:
  type: custom_quadruped
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
    - type: hip_gear_ratio
    - type: knee_gear_ratio
terrain: {type: flat}
objective: {type: C_v}
training:
  mode: meta
  iterations: 1000
  num_envs: 300
  steps_per_env: 50
  checkpoint_every: 5
  meta: {meta_batch: 5, inner_steps: 1}
  terrains:
    - {type: flat}
    - {type: hills}
    - {type: steps}
  init_policy: custom_quadruped-2d
seed: 0
