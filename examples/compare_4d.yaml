# Meta against naive at equal samples in the 4-D space: the Reptile meta-policy
# custom_quadruped-4d and the naive policy custom_quadruped-4d-naive (each from the naive
# 4-D run, then two stages under the relief lift, the mean of late checkpoints; 84.2M and
# 84.5M samples in all) on 16 designs drawn by Latin hypercube over lengths and gears (a
# 5-point grid would be 625 designs), each before and after the same 5 adaptation updates,
# on 2 seeds of 32 episodes of 20 s; flat ground (--terrain hills:mid or steps:mid for
# rough ground). About 20-25 minutes a terrain on 2 cores:
#   legforge compare examples/compare_4d.yaml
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
environment: {preset: stride, follow_ground: true, relief_lift: 0.75}  # the policies' (MODELS.md: the generator follows the ground)
compare:
  meta: custom_quadruped-4d
  naive: custom_quadruped-4d-naive
  designs: 16
  episodes: 32
  seeds: 2
seed: 0
