# Stage 3 ended in a mean of its late checkpoints (the recipe's), the change after
# compare-stage3.yaml: the means of outer updates 9-17 of the replay stage (in the `meta`
# slot) and of the uniform stage (in the `naive` slot), `legforge average
# .../checkpoints/model_{9..17}.pt`, over the same 3 x 3 grid and seeds:
#   legforge compare lab/custom_quadruped-2d-relief/compare-stage3-mean.yaml --terrain steps:mid --out ~/legforge-runs/cmp-stage3-mean/steps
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
  meta: lab/custom_quadruped-2d-relief/stage3-replay-mean9-17.pt
  naive: lab/custom_quadruped-2d-relief/stage3-uniform-mean9-17.pt
  grid: 3
  episodes: 32
  seeds: 2
seed: 0
