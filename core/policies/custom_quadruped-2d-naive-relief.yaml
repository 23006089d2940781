role: naive
summary: 'custom_quadruped-2d-naive fine-tuned in two stages under the relief lift (feet that
  follow the ground, a swing that lifts with the relief), the mean of both stages'' late checkpoints:
  the naive twin of custom_quadruped-2d-relief at equal samples.'
lineage:
- file: examples/train_naive_2d.yaml
  command: legforge train examples/train_naive_2d.yaml --out ~/legforge-runs/naive-2d
  samples: 25600000
- file: examples/train_naive_2d_terrain.yaml
  command: legforge train examples/train_naive_2d_terrain.yaml --out ~/legforge-runs/naive-2d-terrain
  samples: 17920000
- file: examples/train_naive_2d_relief.yaml
  command: legforge train examples/train_naive_2d_relief.yaml --out ~/legforge-runs/ft-relief/run
  samples: 12800000
- file: examples/train_naive_2d_relief_steps.yaml
  command: legforge train examples/train_naive_2d_relief_steps.yaml --out ~/legforge-runs/ft-steps/run
  samples: 12800000
- command: legforge average ~/legforge-runs/ft-relief/run/checkpoints/model_{300..500..10}.pt
    ~/legforge-runs/ft-steps/run/checkpoints/model_{300..500..10}.pt --out core/policies/custom_quadruped-2d-naive-relief.pt
figures:
- what: mid steps, nominal design, 1,200 episodes (three seed sets of 400), falls
  value: 3.7%
  command: legforge evaluate --policy custom_quadruped-2d-naive-relief --terrain steps:mid --episodes
    400 --seed S --json
- what: flat ground, nominal design, 100 episodes, steady velocity / yaw-rate error
  value: 0.083 m/s / 0.126 rad/s
  command: legforge evaluate --policy custom_quadruped-2d-naive-relief --episodes 100 --adapt
    5 --json
- what: hard hills / hard steps, nominal design, 100 episodes, falls
  value: 11% / 74%
  command: legforge evaluate --policy custom_quadruped-2d-naive-relief --terrain hills:hard --episodes
    100 --json
logs: lab/custom_quadruped-2d-relief at commit 2ce3eb8 (its README, now in docs/notes/lineage/, lists the files)
