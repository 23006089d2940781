# Stage 2 of the 4-D (lengths and gears) policies for rough ground, its naive twin: stage
# 1 fine-tuned under the relief lift (500 PPO updates, 12.8M samples, half its robots on
# steps), the recipe of the 2-D pair (MODELS.md). The shipped custom_quadruped-4d-naive is
# the mean of both stages' late checkpoints.
#   legforge train examples/train_naive_4d_relief_steps.yaml \
#     --out ~/legforge-runs/naive-4d-relief-steps/run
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
  type: naive
  redraw: episode_end
  iterations: 500
  num_envs: 512
  steps_per_env: 50
  checkpoint_every: 10
  terrains:
    - {type: flat}
    - {type: hills}
    - {type: steps}
    - {type: steps}
  init_policy: ~/legforge-runs/naive-4d-relief/run
seed: 0
