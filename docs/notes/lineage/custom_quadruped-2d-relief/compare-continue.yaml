# The relief recipe with the tasks' episodes under way from its first stage
# (continue-stage1.yaml, continue-stage2.yaml; the mean of both stages' outer updates
# 17-34, continue-mean-both-stages.pt, in the `meta` slot) against the same recipe with
# episodes reset (mean-both-stages.pt, in the `naive` slot: both are Reptile policies
# here), over the 3 x 3 grid and seeds of compare-stage3.yaml:
#   legforge compare lab/custom_quadruped-2d-relief/compare-continue.yaml --terrain steps:mid --out ~/legforge-runs/cmp-continue/steps
#   legforge compare lab/custom_quadruped-2d-relief/compare-continue.yaml --out ~/legforge-runs/cmp-continue/flat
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
  meta: lab/custom_quadruped-2d-relief/continue-mean-both-stages.pt
  naive: lab/custom_quadruped-2d-relief/mean-both-stages.pt
  grid: 3
  episodes: 32
  seeds: 2
seed: 0
