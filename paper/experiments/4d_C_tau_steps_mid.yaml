# Paper experiment 3: lengths and gears for C_tau on steps mid
# Belmonte-Baeza et al. 2022 settings: CMA-ES, 30 generations x 35 designs, U = 5 PPO
# updates of T = 50 steps on 300 environments, 250 scoring transitions per environment.
# Expected wall time on the 2-core CI machine (AMD EPYC, AVX2): about 4.4 h, estimated:
# the flat measurement (3.1 h) times the terrain files' ratio (BENCHMARKS.md).
# Run: legforge run paper/experiments/4d_C_tau_steps_mid.yaml
robot:
  type: custom_quadruped
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
    - type: hip_gear_ratio
    - type: knee_gear_ratio
terrain: {type: steps, preset: mid}
objective: {type: C_tau}
optimizer: {type: cmaes, generations: 30, population: 35, sigma: 0.3}
adaptation: {updates: 5, steps_per_env: 50, num_envs: 300}
evaluation:
  steps: 250
# the meta-policy: at equal samples it scores designs better than the naive one on flat
# ground (MODELS.md, examples/compare_4d.yaml; on mid steps, at the nominal design, it has
# the higher reward and the naive one fewer falls)
policy: custom_quadruped-4d
seed: 0
