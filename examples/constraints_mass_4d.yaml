# 4-D design (thigh, shank, hip gear, knee gear) for mechanical power (C_p) on flat
# ground under a mass budget of 50 kg (the nominal design weighs 52.1 kg, so it breaks
# the budget and only lighter, shorter-legged designs are simulated). The link masses
# scale with their lengths; the gears change torque and speed limits and reflected
# inertia, not the mass. A small protocol, a few minutes on 2 cores.
# Run: legforge run examples/constraints_mass_4d.yaml
robot:
  type: custom_quadruped
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
    - type: hip_gear_ratio
    - type: knee_gear_ratio
terrain: {type: flat}
objective: {type: C_p}
constraints:
  - {type: total_mass, max: 50}
optimizer: {type: cmaes, generations: 5, population: 8, sigma: 0.3}
adaptation: {updates: 3, steps_per_env: 40, num_envs: 64}
evaluation: {steps: 150}
policy: custom_quadruped-4d
seed: 0
