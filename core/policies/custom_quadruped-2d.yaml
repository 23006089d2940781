role: meta
summary: 'The Reptile meta-policy over the 2-D length space (thigh and shank scale) on flat ground,
  hills and steps, adapted per candidate design by the scoring''s PPO updates. policy: auto takes it
  on flat ground; on hills and steps custom_quadruped-2d-relief, which falls far less there.'
twin: custom_quadruped-2d-naive
auto_terrains: [flat]
lineage:
- file: examples/train_naive_2d.yaml
  command: legforge train examples/train_naive_2d.yaml --out ~/legforge-runs/naive-2d
  samples: 25600000
- file: examples/train_naive_2d_terrain.yaml
  command: legforge train examples/train_naive_2d_terrain.yaml --out ~/legforge-runs/naive-2d-terrain
    --iterations 350
  samples: 8960000
- file: examples/train_reptile_2d.yaml
  command: legforge train examples/train_reptile_2d.yaml --out ~/legforge-runs/reptile-2d
  samples: 9000000
figures:
- what: flat ground, 5 x 5 grid, 4 seeds of 32 episodes, mean reward per step after adaptation
    against the naive twin's
  value: ahead beyond the 95% interval at 19 of 25 designs, behind at none
  command: legforge compare examples/compare_2d.yaml --seeds 4
- what: mid steps, nominal design, 400 episodes, falls
  value: 18.2%
  command: legforge evaluate --policy custom_quadruped-2d --terrain steps:mid --episodes 400 --json
