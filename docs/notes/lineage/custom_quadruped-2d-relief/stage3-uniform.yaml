# The control of examples/train_reptile_2d_relief_replay.yaml: the same stage 3 with
# uniform designs, one change at a time (MODELS.md):
#   legforge train lab/custom_quadruped-2d-relief/stage3-uniform.yaml --out ~/legforge-runs/meta-relief-uniform/run
robot:
  type: custom_quadruped
  kp_nm_rad: 300
  kd_nms_rad: 6
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: flat}
objective: {type: C_v}
environment: {preset: stride, follow_ground: true, relief_lift: 0.75}
training:
  type: reptile
  iterations: 17
  num_envs: 300
  steps_per_env: 50
  checkpoint_every: 1
  meta_batch: 5
  inner_steps: 5
  inner_learning_rate: 0.0005
  design_sampling: uniform
  terrains:
    - {type: flat}
    - {type: hills}
    - {type: steps}
    - {type: steps}
  # the mean of both stages' outer updates 17-34 (a copy: lab/custom_quadruped-2d-relief/):
  #   legforge average ~/legforge-runs/meta-relief/run/checkpoints/model_{17..34}.pt \
  #     ~/legforge-runs/meta-relief-steps/run/checkpoints/model_{17..34}.pt \
  #     --out ~/legforge-runs/meta-relief/mean-both-stages.pt
  init_policy: ~/legforge-runs/meta-relief/mean-both-stages.pt
seed: 3
