# The shipped custom_quadruped-2d-naive-relief policy: custom_quadruped-2d-naive fine-tuned
# for 500 more PPO updates (12.8M samples, about 33 minutes on 2 cores) on its terrain mix
# under the generator it walks with since 2026-12-15 (feet that follow the ground, a swing
# that lifts with the relief), its robots starting on the curriculum rows that policy had
# reached (docs/notes/models-notebook.md, "custom_quadruped-2d-naive-relief"):
#   legforge train examples/train_naive_2d_relief.yaml --out ~/legforge-runs/ft-relief/run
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
  init_policy: custom_quadruped-2d-naive
seed: 0
