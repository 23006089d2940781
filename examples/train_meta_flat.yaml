# A short real meta-training (first-order MAML, M = 5) over the 2-D length space on
# flat ground; about 20 minutes on 2 cores. legforge train examples/train_meta_flat.yaml
robot:
  type: custom_quadruped
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: flat}
objective: {type: C_v}
training:
  type: fomaml            # first-order MAML (the paper); --mode naive etc. picks another
  iterations: 40
  num_envs: 300
  steps_per_env: 50
  checkpoint_every: 5
  meta_batch: 5
  inner_steps: 1
seed: 0
