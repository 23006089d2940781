# The shipped custom_quadruped-4d-naive policy: plain PPO over the 4-D space of thigh and
# shank scale in [0.6, 1.4], hip gear ratio in [3, 9] and knee gear ratio in [4, 12], on flat
# ground, hills and steps mixed (each terrain its own columns of the curriculum), with the
# recipe of custom_quadruped-2d-naive (stiff joints, the striding generator, designs redrawn
# at each robot's episode end), started from that policy (its two length inputs keep their
# weights, the two gear inputs start at zero weight); 600 PPO updates, 15.4M samples, about
# 45 minutes on 2 cores:
#   legforge train examples/train_naive_4d_terrain.yaml --out ~/legforge-runs/naive-4d-terrain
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
environment: {preset: stride}
training:
  type: naive
  redraw: episode_end
  iterations: 600
  num_envs: 512
  steps_per_env: 50
  checkpoint_every: 10
  terrains:
    - {type: flat}
    - {type: hills}
    - {type: steps}
  init_policy: custom_quadruped-2d-naive
seed: 0
