# Stage 3 with the tasks' episodes under way (stage3-continue.yaml, in the `meta` slot)
# against its control, the same stage with episodes reset (stage3-uniform.yaml, in the
# `naive` slot: both are Reptile policies here), their last weights (outer update 17),
# over the 3 x 3 grid and seeds of compare-stage3.yaml:
#   legforge compare lab/custom_quadruped-2d-relief/compare-stage3-continue.yaml --terrain steps:mid --out ~/legforge-runs/cmp-stage3-continue/steps
#   legforge compare lab/custom_quadruped-2d-relief/compare-stage3-continue.yaml --out ~/legforge-runs/cmp-stage3-continue/flat
robot:
  type: custom_quadruped
  kp_nm_rad: 300
  kd_nms_rad: 6
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: flat}
objective: {type: C_v}
environment: {preset: stride, follow_ground: true, relief_lift: 0.75}  # both policies'
compare:
  meta: lab/custom_quadruped-2d-relief/stage3-continue-update17.pt
  naive: lab/custom_quadruped-2d-relief/stage3-uniform-update17.pt
  grid: 3
  episodes: 32
  seeds: 2
seed: 0
