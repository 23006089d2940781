role: naive
summary: 'Plain PPO over ANYmal B''s thigh and shank scale on flat ground, hills and steps, fine-tuned
  in two stages under the relief lift, the mean of both stages'' late checkpoints: the naive twin of
  anymal_b at about equal samples.'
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
- file: examples/train_naive_anymal_b_relief.yaml
  command: legforge train examples/train_naive_anymal_b_relief.yaml --out ~/legforge-runs/naive-anymal-b-relief/run
  samples: 12800000
- file: examples/train_naive_anymal_b_relief_steps.yaml
  command: legforge train examples/train_naive_anymal_b_relief_steps.yaml --out ~/legforge-runs/naive-anymal-b-relief-steps/run
  samples: 12800000
- command: legforge average ~/legforge-runs/naive-anymal-b-relief/run/checkpoints/model_{300..500..10}.pt ~/legforge-runs/naive-anymal-b-relief-steps/run/checkpoints/model_{300..500..10}.pt
    --out core/policies/anymal_b-naive.pt
figures:
- what: flat ground, 3 x 3 grid, steady velocity error after adaptation (mean / worst)
  value: 0.115 / 0.175 m/s (anymal_b 0.099 / 0.145)
  command: legforge compare examples/compare_anymal_b.yaml --seeds 4
- what: mid steps, 3 x 3 grid, 4 seeds of 32 episodes, falls after adaptation (mean / worst)
  value: 25.7% / 36.7% (anymal_b 24.6% / 37.5%)
  command: legforge compare examples/compare_anymal_b.yaml --terrain steps:mid --seeds 4
- what: mid steps, nominal design, 400 episodes, falls after adaptation
  value: 19.2% (anymal_b 19.0% on the same seed)
  command: legforge evaluate --policy anymal_b-naive --terrain steps:mid --episodes 400 --adapt 5 --json
- what: mid hills, 3 x 3 grid, 4 seeds of 32 episodes, falls after adaptation (mean / worst)
  value: 3.5% / 7.0% (anymal_b 2.7% / 6.2%)
  command: legforge compare examples/compare_anymal_b.yaml --terrain hills:mid --seeds 4
logs: lab/anymal_b-relief at commit 2ce3eb8 (its README, now in docs/notes/lineage/, lists the files)
