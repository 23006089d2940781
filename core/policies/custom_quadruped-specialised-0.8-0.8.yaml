role: specialised
summary: 'Plain PPO on the one design (0.8, 0.8), flat ground, trained until its learning curve
  was flat: the controller a design gets of its own, for legforge compare.'
lineage:
- file: examples/train_naive_2d.yaml
  command: legforge train examples/train_naive_2d.yaml --out ~/legforge-runs/naive-2d
  samples: 25600000
- file: examples/train_naive_2d_terrain.yaml
  command: legforge train examples/train_naive_2d_terrain.yaml --out ~/legforge-runs/naive-2d-terrain
  samples: 17920000
- file: examples/train_specialised_2d.yaml
  command: legforge train examples/train_specialised_2d.yaml --set thigh_length_scale=0.8 --set
    shank_length_scale=0.8 --out ~/legforge-runs/spec2-0.8
  samples: 3072000
