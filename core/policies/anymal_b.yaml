role: meta
summary: 'The Reptile meta-policy over ANYmal B''s thigh and shank scale on flat ground, hills and
  steps (the Vitruvio comparison, paper/experiments/anymal_b_*): the first Reptile stage fine-tuned in two
  Reptile stages under the relief lift (feet that follow the ground, a swing that lifts with the relief),
  the mean of both stages'' late outer updates.'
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
- file: examples/train_reptile_anymal_b_relief.yaml
  command: legforge train examples/train_reptile_anymal_b_relief.yaml --out ~/legforge-runs/reptile-anymal-b-relief/run
  samples: 12750000
- file: examples/train_reptile_anymal_b_relief_steps.yaml
  command: legforge train examples/train_reptile_anymal_b_relief_steps.yaml --out ~/legforge-runs/reptile-anymal-b-relief-steps/run
  samples: 12750000
- command: legforge average ~/legforge-runs/reptile-anymal-b-relief/run/checkpoints/model_{17..34}.pt ~/legforge-runs/reptile-anymal-b-relief-steps/run/checkpoints/model_{17..34}.pt
    --out core/policies/anymal_b.pt
figures:
- what: mid steps, nominal design, 800 episodes (two seed sets of 400), falls after adaptation
  value: 18.2% (the first Reptile stage, shipped until 2026-12-22, 32.1%)
  command: legforge evaluate --policy anymal_b --terrain steps:mid --episodes 400 --seed S --adapt 5 --json
- what: flat ground, 3 x 3 grid, 4 seeds of 32 episodes, mean reward per step after adaptation
    against the naive twin's
  value: ahead beyond the interval at 9 of 9
  command: legforge compare examples/compare_anymal_b.yaml --seeds 4
- what: flat ground, 3 x 3 grid, 4 seeds of 32 episodes, falls after adaptation per design
  value: at most 2.3%, over 2% at 2 of 9 (its twin at most 5.5%)
  command: legforge compare examples/compare_anymal_b.yaml --seeds 4
- what: mid steps, 3 x 3 grid, 4 seeds of 32 episodes, mean reward per step after adaptation
    against the naive twin's
  value: ahead by the mean at 9 of 9 (beyond the interval at 4), behind at none
  command: legforge compare examples/compare_anymal_b.yaml --terrain steps:mid --seeds 4
- what: mid hills, 3 x 3 grid, 4 seeds of 32 episodes, mean reward per step after adaptation
    against the naive twin's
  value: ahead beyond the interval at 9 of 9
  command: legforge compare examples/compare_anymal_b.yaml --terrain hills:mid --seeds 4
- what: mid hills, 3 x 3 grid, 4 seeds of 32 episodes, falls after adaptation per design
  value: 0.8-6.2%, 2.7% on average (the first Reptile stage 3-23% on 2 seeds)
  command: legforge compare examples/compare_anymal_b.yaml --terrain hills:mid --seeds 4
- what: hard hills, nominal design, 100 episodes, falls after adaptation
  value: 23% (the first Reptile stage 57%)
  command: legforge evaluate --policy anymal_b --terrain hills:hard --episodes 100 --adapt 5 --json
- what: hard steps, nominal design, 100 episodes, falls after adaptation
  value: 89% (the first Reptile stage 98%)
  command: legforge evaluate --policy anymal_b --terrain steps:hard --episodes 100 --adapt 5 --json
logs: lab/anymal_b-relief at commit 2ce3eb8 (its README, now in docs/notes/lineage/, lists the files)
