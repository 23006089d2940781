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
  meta: lab/anymal_b-relief/both-stages-mean17-34.pt
  naive: lab/anymal_b-relief/naive-both-stages-mean300-500.pt
  grid: 3
  episodes: 32
  seeds: 2
seed: 0
