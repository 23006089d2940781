# The 2-D meta-policy under the relief lift against its naive twin at equal samples: the
# candidate lab/custom_quadruped-2d-relief/mean-both-stages.pt (Reptile from
# custom_quadruped-2d, two stages under the relief lift, the mean of late checkpoints) and
# custom_quadruped-2d-naive-relief (the same stages, plain PPO) over a 3 x 3 grid of the
# 2-D length space, each before and after the same 5 adaptation updates, on 2 seeds of 32
# episodes of 20 s, on the terrain given (run from the repository root; kept here, not in
# examples/, until the candidate ships):
#   legforge compare lab/custom_quadruped-2d-relief/compare.yaml --terrain steps:mid --out ~/legforge-runs/cmp2d-relief/steps
#   legforge compare lab/custom_quadruped-2d-relief/compare.yaml --terrain hills:mid --out ~/legforge-runs/cmp2d-relief/hills
#   legforge compare lab/custom_quadruped-2d-relief/compare.yaml --out ~/legforge-runs/cmp2d-relief/flat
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
  meta: lab/custom_quadruped-2d-relief/mean-both-stages.pt
  naive: custom_quadruped-2d-naive-relief
  grid: 3
  episodes: 32
  seeds: 2
seed: 0
