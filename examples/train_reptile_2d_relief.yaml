# Stage 1 of the 2-D meta-policy that walks rough ground: the Reptile policy
# custom_quadruped-2d meta-fine-tuned under the generator its naive twin
# custom_quadruped-2d-naive-relief was fine-tuned under (feet that follow the ground, a
# swing that lifts with the relief), for the samples that twin's first stage took
# (34 outer updates x 375,000 = 12.75M against 500 x 25,600 = 12.8M). The inner loop is
# the scoring's adaptation (K = U = 5 PPO updates of T = 50 steps on N = 300 robots, a
# fresh Adam at 5e-4). About 30 minutes on 2 cores:
#   legforge train examples/train_reptile_2d_relief.yaml --out ~/legforge-runs/meta-relief/run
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
  terrains:
    - {type: flat}
    - {type: hills}
    - {type: steps}
  init_policy: custom_quadruped-2d
seed: 0
