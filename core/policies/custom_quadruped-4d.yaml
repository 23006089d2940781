role: meta
summary: The Reptile meta-policy over thigh and shank scale and hip and knee gear ratios on flat
  ground, hills and steps.
twin: custom_quadruped-4d-naive
lineage:
- file: examples/train_naive_2d.yaml
  command: legforge train examples/train_naive_2d.yaml --out ~/legforge-runs/naive-2d
  samples: 25600000
- file: examples/train_naive_2d_terrain.yaml
  command: legforge train examples/train_naive_2d_terrain.yaml --out ~/legforge-runs/naive-2d-terrain
  samples: 17920000
- file: examples/train_naive_4d_terrain.yaml
  command: legforge train examples/train_naive_4d_terrain.yaml --out ~/legforge-runs/naive-4d-terrain
    --iterations 300
  samples: 7680000
- file: examples/train_reptile_4d.yaml
  command: legforge train examples/train_reptile_4d.yaml --out ~/legforge-runs/reptile-4d
  samples: 7500000
figures:
- what: flat ground, 16 Latin-hypercube designs, 2 seeds of 32 episodes, mean reward per step
    after adaptation against the naive twin's
  value: ahead by the mean at 16 of 16 (beyond the interval at 7), behind at none
  command: legforge compare examples/compare_4d.yaml
- what: flat ground, 16 designs, steady velocity error after adaptation (mean / worst)
  value: 0.090 / 0.101 m/s
  command: legforge compare examples/compare_4d.yaml
