role: meta
summary: The Reptile meta-policy over the Unitree Go1's thigh and calf scale (its MuJoCo Menagerie
  model file, examples/go1/) on flat ground, adapted per candidate design by the scoring's PPO
  updates.
twin: go1-naive
lineage:
- file: examples/go1/train_naive.yaml
  command: legforge train examples/go1/train_naive.yaml --out ~/legforge-runs/go1-naive --iterations
    500
  samples: 12800000
- file: examples/go1/train_reptile.yaml
  command: legforge train examples/go1/train_reptile.yaml --out ~/legforge-runs/go1-reptile
  samples: 12750000
figures:
- what: flat ground, nominal design, 100 episodes of 20 s, steady velocity error / yaw-rate
    error / falls
  value: 0.047 m/s / 0.067 rad/s / 1%
  command: legforge evaluate --policy go1 --episodes 100 --json
- what: flat ground, 100 episodes of 20 s without adaptation, falls at (thigh, calf) (0.6, 0.6),
    (1.4, 1.4), (0.6, 1.4), (1.4, 0.6)
  value: 11%, 24%, 59%, 99% (the naive twin 0%, 21%, 7%, 62%)
  command: legforge evaluate --policy go1 --episodes 100 --json --set thigh_length_scale=1.4
    --set shank_length_scale=0.6
- what: flat ground, 3 x 3 grid, 2 seeds of 32 episodes, mean reward per step after adaptation
    against the naive twin's
  value: ahead beyond the interval at 1 of 9 designs (the nominal), behind beyond it at 1 (1.0,
    0.6), behind by the mean at 6; falls more at 7
  command: legforge compare examples/go1/compare.yaml
logs: lab/go1-reptile at commit 2ce3eb8 (its README, now in docs/notes/lineage/, lists the files)
