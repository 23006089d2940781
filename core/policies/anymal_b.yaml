role: meta
summary: The Reptile meta-policy over ANYmal B's thigh and shank scale on flat ground, hills and
  steps (the Vitruvio comparison, examples/paper/anymal_b_*).
twin: anymal_b-naive
lineage:
- file: examples/train_naive_2d.yaml
  command: legforge train examples/train_naive_2d.yaml --out ~/legforge-runs/naive-2d
  samples: 25600000
- file: examples/train_naive_2d_terrain.yaml
  command: legforge train examples/train_naive_2d_terrain.yaml --out ~/legforge-runs/naive-2d-terrain
  samples: 17920000
- file: examples/train_naive_anymal_b_terrain.yaml
  command: legforge train examples/train_naive_anymal_b_terrain.yaml --out ~/legforge-runs/naive-anymal-b
    --iterations 210
  samples: 5376000
- file: examples/train_reptile_anymal_b.yaml
  command: legforge train examples/train_reptile_anymal_b.yaml --out ~/legforge-runs/reptile-anymal-b
  samples: 6000000
figures:
- what: flat ground, 3 x 3 grid, 2 seeds of 32 episodes, mean reward per step after adaptation
    against the naive twin's
  value: ahead by the mean at 9 of 9 (beyond the interval at 4), behind at none
  command: legforge compare examples/compare_anymal_b.yaml
- what: mid hills, 3 x 3 grid, falls after adaptation per design
  value: 3-23% (naive twin 9-36%)
  command: legforge compare examples/compare_anymal_b.yaml --terrain hills:mid
