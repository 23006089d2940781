# Meta against naive at equal samples for ANYmal B: the Reptile meta-policy anymal_b and
# the naive policy anymal_b-naive (each trained in three stages from the naive run's update
# 210, the last two under the relief lift: 31.5M and 31.7M samples) over a 3 x 3 grid of
# thigh and shank scale, each before and after the same 5 adaptation updates, on 2 seeds
# of 32 episodes of 20 s; flat ground. About 10 minutes on 2 cores (on mid hills or mid
# steps: --terrain hills:mid, --terrain steps:mid):
#   legforge compare examples/compare_anymal_b.yaml
robot:
  type: anymal_b
  kp_nm_rad: 300
  kd_nms_rad: 6
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: flat}
objective: {type: C_v}
environment: {preset: stride, follow_ground: true, relief_lift: 0.3}  # the policies' (MODELS.md: the generator follows the ground)
compare:
  meta: anymal_b
  naive: anymal_b-naive
  grid: 3
  episodes: 32
  seeds: 2
seed: 0
