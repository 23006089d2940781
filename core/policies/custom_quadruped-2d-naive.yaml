role: naive
summary: >-
  Plain PPO over the 2-D length space on flat ground, hills and steps: the naive twin of
  custom_quadruped-2d at equal samples, and where the 4-D and ANYmal B policies start.
lineage:
  - file: examples/train_naive_2d.yaml
    command: legforge train examples/train_naive_2d.yaml --out ~/legforge-runs/naive-2d
    samples: 25600000
  - file: examples/train_naive_2d_terrain.yaml
    command: legforge train examples/train_naive_2d_terrain.yaml --out ~/legforge-runs/naive-2d-terrain
    samples: 17920000
figures:
  - what: flat ground, nominal design, 100 episodes of 20 s, steady velocity error
    value: 0.082 m/s
    command: legforge evaluate --policy custom_quadruped-2d-naive --episodes 100 --json
  - what: flat ground, nominal design, 100 episodes, yaw-rate error
    value: 0.148 rad/s
    command: legforge evaluate --policy custom_quadruped-2d-naive --episodes 100 --json
  - what: mid steps, nominal design, 400 episodes, falls
    value: 20.8%
    command: legforge evaluate --policy custom_quadruped-2d-naive --terrain steps:mid --episodes 400 --json
