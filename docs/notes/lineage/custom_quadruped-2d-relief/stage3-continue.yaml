# Stage 3 with the tasks' episodes under way (task_episodes: continue), against its
# control stage3-uniform.yaml: the same file but this key, one change at a time (MODELS.md,
# "Why the meta-policies fall more than their twins"):
#   legforge train lab/custom_quadruped-2d-relief/stage3-continue.yaml --out ~/legforge-runs/meta-relief-continue/run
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
  task_episodes: continue  # each slot keeps its design 4 outer updates (20 s of episode)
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
