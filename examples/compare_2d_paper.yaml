# The comparison of 2026-12-12 (MODELS.md), policies of the paper's environment trained
# with locked abduction joints: meta-policy against the naive policy over a 5 x 5 grid of
# the 2-D length space, each before and after the same 5 adaptation updates; flat ground,
# 50 episodes of 20 s per score, one seed (its specialised policies of the paper's
# environment were replaced on 2026-12-14 by ones of the stride environment, so compare
# would refuse them here; the figures they made are in MODELS.md):
#   legforge compare examples/compare_2d_paper.yaml
robot:
  type: custom_quadruped
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: flat}
objective: {type: C_v}
compare:
  meta: custom_quadruped-2d-flat
  naive: custom_quadruped-2d-naive-paper
  grid: 5
seed: 0
