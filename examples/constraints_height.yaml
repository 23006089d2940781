# Flat-ground torque (C_tau) under a standing-height budget. Unconstrained, torque costs
# run to short legs (the optimum sits at the box's lower edge); a minimum standing height
# of 0.6 m (HAA joints above the ground; the nominal design stands at 0.675 m) moves the
# optimum onto that boundary. Infeasible proposals are recorded with their margins and
# never simulated. The quickstart's small protocol, a few minutes on 2 cores.
# Run: legforge run examples/constraints_height.yaml
robot:
  type: custom_quadruped
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: flat}
objective: {type: C_tau}
constraints:
  - {type: standing_height, min: 0.6}
optimizer: {type: cmaes, generations: 10, population: 8, sigma: 0.3}
adaptation: {updates: 3, steps_per_env: 40, num_envs: 64}
evaluation: {steps: 150}
policy: custom_quadruped-2d
seed: 0
