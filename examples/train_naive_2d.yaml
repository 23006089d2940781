# The flat-ground stage of the shipped custom_quadruped-2d-naive policy (its stage 2 is
# examples/train_naive_2d_terrain.yaml): plain PPO, each robot's design drawn uniformly
# from [0.6, 1.4]^2 anew at each of its episode ends, flat ground, the recipe MODELS.md's
# ablation chose (stiff joints, the striding generator, sharp kernels); about 55 minutes
# on 2 cores:
#   legforge train examples/train_naive_2d.yaml --out ~/legforge-runs/naive-2d
robot:
  type: custom_quadruped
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
  iterations: 1000
  num_envs: 512
  steps_per_env: 50
  checkpoint_every: 10
seed: 0
