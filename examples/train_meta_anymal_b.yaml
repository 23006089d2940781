# The shipped anymal_b-flat meta-policy (trained with locked abduction joints; since 2026-12-14
# the Vitruvio comparison, examples/paper/anymal_b_*, names anymal_b, Reptile after the fix):
# first-order MAML (M = 5) over ANYmal B's thigh and shank scale in [0.6, 1.4] on flat ground,
# fine-tuned from custom_quadruped-2d-flat (ANYmal B's legs, 0.25 m and 0.31 m, lie inside
# that policy's range of 0.21-0.49 m; both robots have 12 joints, so the networks fit).
#   legforge train examples/train_meta_anymal_b.yaml --out ~/legforge-runs/meta-anymal-b
#   legforge train examples/train_meta_anymal_b.yaml --resume ~/legforge-runs/meta-anymal-b
robot:
  type: anymal_b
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
  init_policy: custom_quadruped-2d-flat
seed: 0
