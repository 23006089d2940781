# The 4-D meta-policy under the relief lift against its naive twin at equal samples: the
# candidate lab/custom_quadruped-4d-relief/both-stages-mean17-34.pt (Reptile from
# custom_quadruped-4d, two stages under the relief lift, the mean of both stages' updates
# 17-34) and lab/custom_quadruped-4d-naive-relief/both-stages-mean.pt (the same stages,
# plain PPO from custom_quadruped-4d-naive, the mean of both stages' late checkpoints) on
# 16 designs drawn by Latin hypercube over lengths and gears, each before and after the
# same 5 adaptation updates, 32 episodes of 20 s per design and seed, on the terrain given
# (run from the repository root; kept here, not in examples/, until the candidate ships):
#   legforge compare lab/custom_quadruped-4d-relief/compare.yaml --terrain steps:mid --seeds 4 --out ~/legforge-runs/cmp4d-relief/steps
#   legforge compare lab/custom_quadruped-4d-relief/compare.yaml --terrain hills:mid --seeds 4 --out ~/legforge-runs/cmp4d-relief/hills
#   legforge compare lab/custom_quadruped-4d-relief/compare.yaml --seeds 4 --out ~/legforge-runs/cmp4d-relief/flat
robot:
  type: custom_quadruped
  kp_nm_rad: 300
  kd_nms_rad: 6
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
    - type: hip_gear_ratio
    - type: knee_gear_ratio
terrain: {type: flat}
objective: {type: C_v}
environment: {preset: stride, follow_ground: true, relief_lift: 0.75}  # both policies'
compare:
  meta: lab/custom_quadruped-4d-relief/both-stages-mean17-34.pt
  naive: lab/custom_quadruped-4d-naive-relief/both-stages-mean.pt
  designs: 16
  episodes: 32
  seeds: 2
seed: 0
