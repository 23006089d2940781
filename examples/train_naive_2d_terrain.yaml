# The shipped custom_quadruped-2d-naive policy, stage 2: the flat-ground stage
# (examples/train_naive_2d.yaml, run into ~/legforge-runs/naive-2d) fine-tuned on flat ground,
# hills and steps mixed, each terrain its own columns of the curriculum, with the same
# recipe (stiff joints, the striding generator, designs redrawn at each robot's episode
# end); 700 PPO updates, 17.9M samples, about 50 minutes on 2 cores:
#   legforge train examples/train_naive_2d_terrain.yaml --out ~/legforge-runs/naive-2d-terrain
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
  iterations: 700
  num_envs: 512
  steps_per_env: 50
  checkpoint_every: 10
  terrains:
    - {type: flat}
    - {type: hills}
    - {type: steps}
  init_policy: ~/legforge-runs/naive-2d  # the first stage's run folder
seed: 0
