# Meta against naive at equal samples for rough ground in the 2-D length space: the Reptile
# meta-policy custom_quadruped-2d-relief and the naive policy custom_quadruped-2d-naive-relief
# (each from its flat-ground policy, then two stages under the relief lift, the mean of late
# checkpoints; 69.1M samples each) over a 3 x 3 grid of thigh and shank scale, each before
# and after the same 5 adaptation updates, on 2 seeds of 32 episodes of 20 s; flat ground
# (--terrain hills:mid or steps:mid for rough ground). About 20-25 minutes a terrain on
# 2 cores:
#   legforge compare examples/compare_2d_relief.yaml --terrain steps:mid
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
  meta: custom_quadruped-2d-relief
  naive: custom_quadruped-2d-naive-relief
  grid: 3
  episodes: 32
  seeds: 2
seed: 0
