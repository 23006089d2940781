#!/bin/bash
# why the hard-steps C_v optimum loses with its own controller: each fine-tune's checkpoints and the
# meta-policy after U = 5, on each design, 100 episodes of 20 s on hard steps, seed 0
export OMP_WAIT_POLICY=PASSIVE
LF=${LF:-legforge}
V=~/legforge-runs/paper/maps/custom_quadruped-steps-hard-seed0/verify

for d in "0.8 1.2" "1 1"; do
  set -- $d; S="--set thigh_length_scale=$1 --set shank_length_scale=$2"
  for c in model_50 last; do
    $LF evaluate --policy $V/$1-$2/checkpoints/$c.pt $S --terrain steps:hard --episodes 100 --json > ~/steps-why/$1-$2-$c.json
  done
  $LF evaluate --policy custom_quadruped-2d-relief $S --terrain steps:hard --adapt 5 --episodes 100 --json > ~/steps-why/$1-$2-meta.json
done
echo done
