# Stage 1 of the ANYmal B policies for rough ground, its naive twin: anymal_b-naive's
# first stage (train_naive_anymal_b_terrain.yaml) fine-tuned under the relief lift (500
# PPO updates, 12.8M samples), the recipe of the 2-D pair (MODELS.md). The shipped
# anymal_b-naive is the mean of both stages' late checkpoints.
#   legforge train examples/train_naive_anymal_b_relief.yaml \
#     --out ~/legforge-runs/naive-anymal-b-relief/run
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
  init_policy: ~/legforge-runs/naive-anymal-b  # its first stage (anymal_b-naive until 2026-12-22)
seed: 0
