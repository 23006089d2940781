# Stage 1 of the ANYmal B policies for rough ground, the meta-policy: the first Reptile
# stage (train_reptile_anymal_b.yaml) fine-tuned under the relief lift (34 outer updates,
# 12.75M samples), the recipe of the 2-D pair (MODELS.md). The shipped anymal_b is the
# mean of both stages' late outer updates.
#   legforge train examples/train_reptile_anymal_b_relief.yaml \
#     --out ~/legforge-runs/reptile-anymal-b-relief/run
robot:
  type: anymal_b
  kp_nm_rad: 300
  kd_nms_rad: 6
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: flat}
objective: {type: C_v}
environment: {preset: stride, follow_ground: true, relief_lift: 0.3}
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
  init_policy: ~/legforge-runs/reptile-anymal-b  # the first Reptile stage (anymal_b until 2026-12-22)
seed: 0
