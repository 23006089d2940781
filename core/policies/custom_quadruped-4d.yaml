role: meta
summary: 'The Reptile meta-policy over thigh and shank scale and hip and knee gear ratios on flat ground,
  hills and steps: the flat-ground meta-policy fine-tuned in two Reptile stages under the relief lift
  (feet that follow the ground, a swing that lifts with the relief), the mean of both stages'' late outer
  updates.'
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
- file: examples/train_reptile_4d_relief.yaml
  command: legforge train examples/train_reptile_4d_relief.yaml --out ~/legforge-runs/reptile-4d-relief/run
  samples: 12750000
- file: examples/train_reptile_4d_relief_steps.yaml
  command: legforge train examples/train_reptile_4d_relief_steps.yaml --out ~/legforge-runs/reptile-4d-relief-steps/run
  samples: 12750000
- command: legforge average ~/legforge-runs/reptile-4d-relief/run/checkpoints/model_{17..34}.pt ~/legforge-runs/reptile-4d-relief-steps/run/checkpoints/model_{17..34}.pt
    --out core/policies/custom_quadruped-4d.pt
figures:
- what: mid steps, nominal design, 800 episodes (two seed sets of 400), falls
  value: '4.0% (the flat-ground stage: 31.0%)'
  command: legforge evaluate --policy custom_quadruped-4d --terrain steps:mid --episodes 400 --seed S
    --json
- what: flat ground, 16 Latin-hypercube designs, 2 seeds of 32 episodes, mean reward per step after adaptation
    against the naive twin's
  value: ahead by the mean at 16 of 16 (beyond the interval at 9), behind at none
  command: legforge compare examples/compare_4d.yaml
- what: mid hills, 16 Latin-hypercube designs, 2 seeds of 32 episodes, mean reward per step after adaptation
    against the naive twin's
  value: ahead by the mean at 15 of 16 (beyond the interval at 2), behind at none
  command: legforge compare examples/compare_4d.yaml --terrain hills:mid
- what: mid steps, 16 Latin-hypercube designs, 2 seeds of 32 episodes, mean reward per step after adaptation
    against the naive twin's
  value: ahead by the mean at 16 of 16 (beyond the interval at 3), behind at none
  command: legforge compare examples/compare_4d.yaml --terrain steps:mid
- what: flat ground, 16 designs, steady velocity error after adaptation (mean / worst)
  value: 0.081 / 0.101 m/s
  command: legforge compare examples/compare_4d.yaml
- what: mid hills, nominal design, 200 episodes, falls
  value: 0.0%
  command: legforge evaluate --policy custom_quadruped-4d --terrain hills:mid --episodes 200 --json
logs: lab/custom_quadruped-4d-relief at commit 2ce3eb8 (its README, now in docs/notes/lineage/, lists the files)
