# Paper experiment 4: ANYmal B on flat ground at 0.36 m/s, torque; its cost maps: legforge costmap paper/experiments/anymal_b_torque.yaml --grid 12x12
# Belmonte-Baeza et al. 2022 settings: CMA-ES, 30 generations x 35 designs, U = 5 PPO
# updates of T = 50 steps on 300 environments, 250 scoring transitions per environment.
# Expected wall time on the 2-core CI machine (AMD EPYC, AVX2): about 3.1 h, as
# measured for custom_quadruped on flat ground (1051 evaluations; BENCHMARKS.md).
# The 12 x 12 cost maps of torque, power and mcot come from one costmap run.
# Run: legforge run paper/experiments/anymal_b_torque.yaml
robot:
  type: anymal_b
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: flat}
objective: {type: torque}
optimizer: {type: cmaes, generations: 30, population: 35, sigma: 0.3}
adaptation: {updates: 5, steps_per_env: 50, num_envs: 300}
evaluation:
  steps: 250
  commands:
    v_x_mps: [0.36, 0.36]   # Vitruvio's forward command
    v_y_mps: [0.0, 0.0]
    w_z_rad_s: [0.0, 0.0]
# the meta-policy: at equal samples it scores designs better than the naive one on flat
# ground, mid hills and mid steps (MODELS.md, examples/compare_anymal_b.yaml)
policy: anymal_b
seed: 0
