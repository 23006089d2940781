# Paper experiment 3: lengths and gears for C_p on hills mid
# Belmonte-Baeza et al. 2022 settings: CMA-ES, 30 generations x 35 designs, U = 5 PPO
# updates of T = 50 steps on 300 environments, 250 scoring transitions per environment.
# Expected wall time on the 2-core CI machine (AMD EPYC, AVX2): about 4.4 h, estimated:
# the flat measurement (3.1 h) times the terrain files' ratio (BENCHMARKS.md).
# Run: legforge run paper/experiments/4d_C_p_hills_mid.yaml
robot:
  type: custom_quadruped
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
    - type: hip_gear_ratio
    - type: knee_gear_ratio
terrain: {type: hills, preset: mid}
objective: {type: C_p}
optimizer: {type: cmaes, generations: 30, population: 35, sigma: 0.3}
adaptation: {updates: 5, steps_per_env: 50, num_envs: 300}
evaluation:
  steps: 250
# the meta-policy: at equal samples it scores designs better than the naive one on flat
# ground (MODELS.md, examples/compare_4d.yaml)
policy: custom_quadruped-4d
seed: 0
