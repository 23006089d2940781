# Stage 2 of the 4-D (lengths and gears) policies for rough ground, the meta-policy: stage
# 1 fine-tuned under the relief lift (34 outer updates, 12.75M samples, half its robots on
# steps), the recipe of the 2-D pair (MODELS.md). The shipped custom_quadruped-4d is the
# mean of both stages' late checkpoints.
#   legforge train examples/train_reptile_4d_relief_steps.yaml \
#     --out ~/legforge-runs/reptile-4d-relief-steps/run
robot:
  type: custom_quadruped
  kp_nm_rad: 300
  kd_nms_rad: 6
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
    - type: hip_gear_ratio
    - type: knee_gear_ratio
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
  init_policy: ~/legforge-runs/reptile-4d-relief/run
seed: 0
