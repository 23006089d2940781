# The second stage of the shipped custom_quadruped-2d-naive-relief policy: the first stage
# (examples/train_naive_2d_relief.yaml, run into ~/legforge-runs/ft-relief/run) trained 500 more PPO updates
# (12.8M samples, 27 minutes on 2 cores) with half its robots on steps. The shipped
# weights are the mean of both stages' checkpoints 300 to 500 (MODELS.md,
# "custom_quadruped-2d-naive-relief"):
#   legforge train examples/train_naive_2d_relief_steps.yaml --out ~/legforge-runs/ft-steps/run
#   legforge average ~/legforge-runs/ft-relief/run/checkpoints/model_{300..500..10}.pt \
#     ~/legforge-runs/ft-steps/run/checkpoints/model_{300..500..10}.pt --out relief.pt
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
  init_policy: ~/legforge-runs/ft-relief/run  # the first stage's run folder
seed: 0
