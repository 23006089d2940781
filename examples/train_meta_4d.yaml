# The custom_quadruped-4d meta-policy shipped until 2026-12-14 (trained with locked
# abduction joints; replaced by examples/train_reptile_4d.yaml's): first-order MAML (M = 5) over the 4-D space
# of thigh and shank scale [0.6, 1.4] and hip and knee gear ratio, on flat ground, started
# from the naive 2-D policy custom_quadruped-2d-naive-paper (its design inputs for the two lengths
# keep their weights, the two gear inputs start at zero). Hours on 2 cores:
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
  type: fomaml            # first-order MAML (the paper); --mode naive etc. picks another
  iterations: 1000
  num_envs: 300
  steps_per_env: 50
  checkpoint_every: 5
  meta_batch: 5
  inner_steps: 1
  init_policy: custom_quadruped-2d-naive-paper
seed: 0
