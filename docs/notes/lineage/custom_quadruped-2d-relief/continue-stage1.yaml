# The relief recipe with the tasks' episodes under way from its first stage: stage 1,
# examples/train_reptile_2d_relief.yaml with task_episodes: continue, one change at a time
# (MODELS.md, "The relief recipe with the episodes under way"):
#   legforge train lab/custom_quadruped-2d-relief/continue-stage1.yaml --out ~/legforge-runs/meta-relief-cont1/run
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
  task_episodes: continue  # each slot keeps its design 4 outer updates (20 s of episode)
  terrains:
    - {type: flat}
    - {type: hills}
    - {type: steps}
  init_policy: custom_quadruped-2d
seed: 0
