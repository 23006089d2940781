# Link lengths and gearboxes from catalogues: hip and knee gears come in a few ratios
# (the optimiser proposes only those), thigh and shank lengths are free; velocity
# tracking (C_v) on flat ground with the shipped 4-D meta-policy custom_quadruped-4d.
# About 2 minutes on the 2-core CI machine (5 generations of 8, plus the nominal design).
#   legforge run examples/gear_catalogue.yaml
robot:
  type: custom_quadruped
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
    - {type: hip_gear_ratio, choices: [4.0, 5.6, 7.0, 9.0]}
    - {type: knee_gear_ratio, choices: [6.0, 8.0, 10.0, 12.0]}
terrain: {type: flat}
objective: {type: C_v}
optimizer: {type: cmaes, generations: 5, population: 8, sigma: 0.4}
policy: custom_quadruped-4d
adaptation: {updates: 2, steps_per_env: 50, num_envs: 64}
evaluation: {steps: 250}
seed: 0
