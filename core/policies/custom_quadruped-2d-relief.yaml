role: meta
summary: 'The Reptile meta-policy over the 2-D length space for rough ground: custom_quadruped-2d
  meta-fine-tuned in two Reptile stages under the relief lift (feet that follow the ground, a swing
  that lifts with the relief), the mean of both stages'' late outer updates. policy: auto takes it
  on hills and steps, and custom_quadruped-2d on flat ground, where that one falls less.'
twin: custom_quadruped-2d-naive-relief
auto_terrains: [hills, steps]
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
- file: examples/train_reptile_2d_relief.yaml
  command: legforge train examples/train_reptile_2d_relief.yaml --out ~/legforge-runs/meta-relief/run
  samples: 12750000
- file: examples/train_reptile_2d_relief_steps.yaml
  command: legforge train examples/train_reptile_2d_relief_steps.yaml --out ~/legforge-runs/meta-relief-steps/run
  samples: 12750000
- command: legforge average ~/legforge-runs/meta-relief/run/checkpoints/model_{17..34}.pt ~/legforge-runs/meta-relief-steps/run/checkpoints/model_{17..34}.pt
    --out core/policies/custom_quadruped-2d-relief.pt
figures:
- what: mid steps, nominal design, 800 episodes (two seed sets of 400), falls
  value: '5.1% (custom_quadruped-2d: 18.2% on 400)'
  command: legforge evaluate --policy custom_quadruped-2d-relief --terrain steps:mid --episodes 400 --seed S
    --json
- what: mid hills, nominal design, 400 episodes (two seed sets of 200), falls
  value: 0.5%
  command: legforge evaluate --policy custom_quadruped-2d-relief --terrain hills:mid --episodes 200 --seed S
    --json
- what: flat ground, nominal design, 100 episodes, steady velocity / yaw-rate error
  value: 0.075 m/s / 0.104 rad/s
  command: legforge evaluate --policy custom_quadruped-2d-relief --episodes 100 --json
- what: hard hills / hard steps, nominal design, 100 episodes, falls
  value: 18% / 87%
  command: legforge evaluate --policy custom_quadruped-2d-relief --terrain hills:hard --episodes 100 --json
- what: mid hills, 3 x 3 grid, 4 seeds of 32 episodes, mean reward per step after adaptation against
    the naive twin's
  value: ahead by the mean at 8 of 9 (beyond the interval at 6), behind beyond the interval at (0.6, 0.6)
  command: legforge compare examples/compare_2d_relief.yaml --terrain hills:mid --seeds 4
- what: mid steps, 3 x 3 grid, 2 seeds of 32 episodes, mean reward per step after adaptation against
    the naive twin's
  value: ahead by the mean at 8 of 9 (beyond the interval at 2), behind beyond the interval at (0.6,
    0.6); falls 14.4% on average (the twin 11.5%)
  command: legforge compare examples/compare_2d_relief.yaml --terrain steps:mid
- what: flat ground, 3 x 3 grid, 4 seeds of 32 episodes, mean reward per step after adaptation against
    the naive twin's
  value: ahead by the mean at 7 of 9 (beyond the interval at 3), behind beyond the interval at (0.6,
    0.6); falls up to 7.8%
  command: legforge compare examples/compare_2d_relief.yaml --seeds 4
logs: lab/custom_quadruped-2d-relief at commit 2ce3eb8 (its README, now in docs/notes/lineage/, lists the files)
