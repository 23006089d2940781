# The custom_quadruped-2d meta-policy shipped until 2026-12-13 (trained with locked
# abduction joints; now examples/train_reptile_2d.yaml): first-order MAML (M = 5) over the 2-D length
# space [0.6, 1.4]^2, on flat ground, hills and steps mixed with the terrain curriculum,
# fine-tuned from the flat-ground policy custom_quadruped-2d-flat. Hours on 2 cores:
#   legforge train examples/train_meta_2d.yaml --out ~/legforge-runs/meta-2d
#   legforge train examples/train_meta_2d.yaml --resume ~/legforge-runs/meta-2d
# or, to go on from the shipped policy in a new run folder (a poor start, MODELS.md):
#   legforge train examples/train_meta_2d.yaml --init-policy custom_quadruped-2d --out DIR
robot:
  type: custom_quadruped
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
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
  terrains:
    - {type: flat}
    - {type: hills}
    - {type: steps}
  init_policy: custom_quadruped-2d-flat
seed: 0
