# Which thigh and shank lengths trade velocity tracking (C_v) against joint torque (torque)
# on flat ground: the whole Pareto front in one run, not one weighted cost.
# About 3 minutes on the 2-core CI machine (6 generations of 8, plus the nominal design).
#   legforge run examples/pareto_torque_vs_tracking.yaml
# No policy: key: the shipped meta-policy that fits the design space and terrain scores it
# (custom_quadruped-2d; `legforge validate` names it).
robot:
  type: custom_quadruped
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: flat}
objective: [{type: C_v}, {type: torque}]
optimizer: {type: cmaes, generations: 6, population: 8, sigma: 0.4}
adaptation: {updates: 2, steps_per_env: 50, num_envs: 64}
evaluation: {steps: 250}
seed: 0
