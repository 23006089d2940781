role: naive
summary: 'Plain PPO over thigh and shank scale and hip and knee gear ratios on flat ground, hills and
  steps, fine-tuned in two stages under the relief lift, the mean of both stages'' late checkpoints: the
  naive twin of custom_quadruped-4d at about equal samples.'
lineage:
- file: examples/train_naive_2d.yaml
  command: legforge train examples/train_naive_2d.yaml --out ~/legforge-runs/naive-2d
  samples: 25600000
- file: examples/train_naive_2d_terrain.yaml
  command: legforge train examples/train_naive_2d_terrain.yaml --out ~/legforge-runs/naive-2d-terrain
  samples: 17920000
- file: examples/train_naive_4d_terrain.yaml
  command: legforge train examples/train_naive_4d_terrain.yaml --out ~/legforge-runs/naive-4d-terrain
  samples: 15360000
- file: examples/train_naive_4d_relief.yaml
  command: legforge train examples/train_naive_4d_relief.yaml --out ~/legforge-runs/naive-4d-relief/run
  samples: 12800000
- file: examples/train_naive_4d_relief_steps.yaml
  command: legforge train examples/train_naive_4d_relief_steps.yaml --out ~/legforge-runs/naive-4d-relief-steps/run
  samples: 12800000
- command: legforge average ~/legforge-runs/naive-4d-relief/run/checkpoints/model_{300..500..10}.pt ~/legforge-runs/naive-4d-relief-steps/run/checkpoints/model_{300..500..10}.pt
    --out core/policies/custom_quadruped-4d-naive.pt
figures:
- what: flat ground, 16 Latin-hypercube designs, steady velocity error after adaptation (mean / worst)
  value: 0.101 / 0.129 m/s
  command: legforge compare examples/compare_4d.yaml
- what: mid steps, 16 designs, 2 seeds of 32 episodes, falls after adaptation (mean / worst)
  value: 20.9% / 57.8%
  command: legforge compare examples/compare_4d.yaml --terrain steps:mid
- what: mid steps, nominal design, 400 episodes, falls
  value: '10.8% (custom_quadruped-4d: 3.0% on the same seeds)'
  command: legforge evaluate --policy custom_quadruped-4d-naive --terrain steps:mid --episodes 400 --json
logs: lab/custom_quadruped-4d-naive-relief at commit 2ce3eb8 (its README, now in docs/notes/lineage/, lists the files)
