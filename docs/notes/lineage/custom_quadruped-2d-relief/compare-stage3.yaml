# Stage 3's one change, measured: the 2-D relief meta-policy meta-fine-tuned 17 more outer
# updates with prioritised design replay (examples/train_reptile_2d_relief_replay.yaml, in
# the `meta` slot) against the same stage with uniform designs (stage3-uniform.yaml, in the
# `naive` slot: both are Reptile policies here), over the 3 x 3 grid and the seeds of
# compare.yaml, each before and after the same 5 adaptation updates (run from the
# repository root; the weights are the two trainings' last, kept here):
#   legforge compare lab/custom_quadruped-2d-relief/compare-stage3.yaml --terrain steps:mid --out ~/legforge-runs/cmp-stage3/steps
#   legforge compare lab/custom_quadruped-2d-relief/compare-stage3.yaml --out ~/legforge-runs/cmp-stage3/flat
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
  meta: lab/custom_quadruped-2d-relief/stage3-replay-update17.pt
  naive: lab/custom_quadruped-2d-relief/stage3-uniform-update17.pt
  grid: 3
  episodes: 32
  seeds: 2
seed: 0
