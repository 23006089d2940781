role: naive
summary: 'Plain PPO over ANYmal B''s thigh and shank scale on flat ground, hills and steps: the
  naive twin of anymal_b at about equal samples.'
lineage:
- file: examples/train_naive_2d.yaml
  command: legforge train examples/train_naive_2d.yaml --out ~/legforge-runs/naive-2d
  samples: 25600000
- file: examples/train_naive_2d_terrain.yaml
  command: legforge train examples/train_naive_2d_terrain.yaml --out ~/legforge-runs/naive-2d-terrain
  samples: 17920000
- file: examples/train_naive_anymal_b_terrain.yaml
  command: legforge train examples/train_naive_anymal_b_terrain.yaml --out ~/legforge-runs/naive-anymal-b
  samples: 11520000
figures:
- what: flat ground, 3 x 3 grid, steady velocity error after adaptation (mean / worst)
  value: 0.128 / 0.209 m/s
  command: legforge compare examples/compare_anymal_b.yaml
