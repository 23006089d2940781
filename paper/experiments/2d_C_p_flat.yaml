# Paper experiment 2: thigh and shank lengths for C_p on flat
# Belmonte-Baeza et al. 2022 settings: CMA-ES, 30 generations x 35 designs, U = 5 PPO
# updates of T = 50 steps on 300 environments, 250 scoring transitions per environment.
# Expected wall time on the 2-core CI machine (AMD EPYC, AVX2): about 3.1 h, measured:
# 10.75 s per candidate x 1051 evaluations (`legforge bench numerics`, BENCHMARKS.md).
# Run: legforge run paper/experiments/2d_C_p_flat.yaml
robot:
  type: custom_quadruped
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: flat}
objective: {type: C_p}
optimizer: {type: cmaes, generations: 30, population: 35, sigma: 0.3}
adaptation: {updates: 5, steps_per_env: 50, num_envs: 300}
evaluation:
  steps: 250
# the meta-policy: at equal samples it scores designs better than the naive one on flat
# ground and hills (MODELS.md, examples/compare_2d.yaml)
policy: custom_quadruped-2d
seed: 0
