# Paper experiment 2: thigh and shank lengths for C_p on hills hard
# Belmonte-Baeza et al. 2022 settings: CMA-ES, 30 generations x 35 designs, U = 5 PPO
# updates of T = 50 steps on 300 environments, 250 scoring transitions per environment.
# Expected wall time on the 2-core CI machine (AMD EPYC, AVX2): about 4.4 h, estimated:
# the flat measurement (3.1 h) times the terrain files' ratio (BENCHMARKS.md).
# Run: legforge run examples/paper/2d_C_p_hills_hard.yaml
robot:
  type: custom_quadruped
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: hills, preset: hard}
objective: {type: C_p}
optimizer: {type: cmaes, generations: 30, population: 35, sigma: 0.3}
adaptation: {updates: 5, steps_per_env: 50, num_envs: 300}
evaluation:
  steps: 250
# the naive policy fine-tuned under the relief lift, its checkpoints averaged: on mid hills
# it falls in 0-2% at the 9 designs of a 3 x 3 grid (the meta-policy: 2-44%) and earns
# more at all 9 (MODELS.md, "custom_quadruped-2d-naive-relief")
policy: custom_quadruped-2d-naive-relief
seed: 0
