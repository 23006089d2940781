role: naive
summary: 'Plain PPO over the Unitree Go1''s thigh and calf scale (its MuJoCo Menagerie model
  file, examples/go1/), flat ground: the naive twin of go1 at equal samples.'
lineage:
- file: examples/go1/train_naive.yaml
  command: legforge train examples/go1/train_naive.yaml --out ~/legforge-runs/go1-naive
  samples: 25600000
figures:
- what: flat ground, nominal design, 100 episodes of 20 s, steady velocity error / yaw-rate
    error / falls
  value: 0.063 m/s / 0.077 rad/s / 0%
  command: legforge evaluate --policy go1-naive --episodes 100 --json
- what: flat ground, 100 episodes of 20 s without adaptation, falls at (thigh, calf) (0.6, 0.6),
    (1.4, 1.4), (0.6, 1.4), (1.4, 0.6)
  value: 0%, 21%, 7%, 62%
  command: legforge evaluate --policy go1-naive --episodes 100 --json --set thigh_length_scale=1.4
    --set shank_length_scale=0.6
- what: flat ground, 3 x 3 grid, 2 seeds of 32 episodes, falls after adaptation per design
  value: 0-67% (67% at (1.4, 0.6), 14% at (1.4, 1.0), 11% at (0.6, 1.4), 0-6% elsewhere)
  command: legforge compare examples/go1/compare.yaml
logs: lab/go1-naive at commit 2ce3eb8 (its README, now in docs/notes/lineage/, lists the files)
