#!/bin/bash
while pgrep -f eval4d.sh >/dev/null; do sleep 15; done
export OMP_WAIT_POLICY=PASSIVE
L=~/lf-venv/bin/legforge; R=~/legforge-runs; P=$R/4d-both-mean17-34.pt
$L evaluate --policy $P --terrain steps:mid --episodes 400 --seed 1 --json > $R/eval-4d-both-steps-seed1.json
for t in 0.6 1.0 1.4; do for s in 0.6 1.0 1.4; do
  $L evaluate --policy $P --terrain steps:mid --set thigh_length_scale=$t --set shank_length_scale=$s --adapt 5 --episodes 200 --json > $R/grid4d-steps-$t-$s.json
done; done
echo done
