# Quickstart: thigh and shank lengths of custom_quadruped on flat ground, for velocity
# tracking (C_v), with the shipped meta-policy custom_quadruped-2d (Reptile; at equal
# samples it scored designs better than the naive policy: MODELS.md, examples/compare_2d.yaml).
# A small protocol (4 generations of 8 designs, U = 3 adaptation updates of 40 steps on
# 64 environments, 150 scoring steps) so that it finishes in a few minutes on 2 cores;
# the paper's protocol is in paper/experiments/.
# Run: legforge run examples/quickstart.yaml
robot:
  type: custom_quadruped
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: flat}
objective: {type: C_v}
optimizer: {type: cmaes, generations: 4, population: 8, sigma: 0.3}
adaptation: {updates: 3, steps_per_env: 40, num_envs: 64}
evaluation: {steps: 150}
policy: custom_quadruped-2d
seed: 0
