# Stage 2 of the 2-D meta-policy that walks rough ground: stage 1
# (examples/train_reptile_2d_relief.yaml) meta-fine-tuned 34 more outer updates (12.75M
# samples) with half its tasks on steps, as its naive twin's second stage was. The shipped
# custom_quadruped-2d-relief is the mean of both stages' late checkpoints (its card:
# legforge policies custom_quadruped-2d-relief):
#   legforge train examples/train_reptile_2d_relief_steps.yaml \
#     --out ~/legforge-runs/meta-relief-steps/run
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
  iterations: 34
  num_envs: 300
  steps_per_env: 50
  checkpoint_every: 1
  meta_batch: 5
  inner_steps: 5
  inner_learning_rate: 0.0005
  terrains:
    - {type: flat}
    - {type: hills}
    - {type: steps}
    - {type: steps}
  init_policy: ~/legforge-runs/meta-relief/run  # the first stage's run folder
seed: 0
