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
  value: 0.110 / 0.167 m/s
  command: legforge compare examples/compare_anymal_b.yaml
- what: mid steps, 3 x 3 grid, 2 seeds of 32 episodes, falls after adaptation (mean / worst)
  value: 25.2% / 35.9%
  command: legforge compare examples/compare_anymal_b.yaml --terrain steps:mid
- what: mid steps, nominal design, 400 episodes, falls after adaptation
  value: 19.2% (anymal_b 19.0% on the same seed)
  command: legforge evaluate --policy anymal_b-naive --terrain steps:mid --episodes 400 --adapt 5 --json
- what: mid hills, 3 x 3 grid, 2 seeds of 32 episodes, falls after adaptation (mean / worst)
  value: 2.8% / 9.4%
  command: legforge compare examples/compare_anymal_b.yaml --terrain hills:mid
