# Paper experiment 2: thigh and shank lengths for C_v on hills easy
# Belmonte-Baeza et al. 2022 settings: CMA-ES, 30 generations x 35 designs, U = 5 PPO
# updates of T = 50 steps on 300 environments, 250 scoring transitions per environment.
# Expected wall time on the 2-core CI machine (AMD EPYC, AVX2): about 4.4 h, estimated:
# the flat measurement (3.1 h) times the terrain files' ratio (BENCHMARKS.md).
# Run: legforge run paper/experiments/2d_C_v_hills_easy.yaml
robot:
  type: custom_quadruped
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: hills, preset: easy}
objective: {type: C_v}
optimizer: {type: cmaes, generations: 30, population: 35, sigma: 0.3}
adaptation: {updates: 5, steps_per_env: 50, num_envs: 300}
evaluation:
  steps: 250
# the 2-D meta-policy for rough ground (custom_quadruped-2d under the relief lift, what
# policy: auto takes on hills and steps): on mid hills it falls far less than
# custom_quadruped-2d (MODELS.md, "Where the meta-policies stand")
policy: custom_quadruped-2d-relief
seed: 0
