# The first stage of the anymal_b-naive policy (shipped as anymal_b-naive until 2026-12-22): plain PPO over ANYmal B's thigh and shank scale in
# [0.6, 1.4] on flat ground, hills and steps mixed (each terrain its own columns of the
# curriculum), with the recipe of custom_quadruped-2d-naive (stiff joints, the striding
# generator, designs redrawn at each robot's episode end), started from that policy (both
# robots have 12 joints and the same observation, so the networks fit; ANYmal B's legs,
# 0.25 m and 0.31 m, lie inside that policy's range of 0.21-0.49 m); 450 PPO updates,
# 11.5M samples, about 30 minutes on 2 cores:
#   legforge train examples/train_naive_anymal_b_terrain.yaml --out ~/legforge-runs/naive-anymal-b
robot:
  type: anymal_b
  kp_nm_rad: 300
  kd_nms_rad: 6
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: flat}
objective: {type: C_v}
environment: {preset: stride}
training:
  type: naive
  redraw: episode_end
  iterations: 450
  num_envs: 512
  steps_per_env: 50
  checkpoint_every: 10
  terrains:
    - {type: flat}
    - {type: hills}
    - {type: steps}
  init_policy: custom_quadruped-2d-naive
seed: 0
