#!/bin/bash
export OMP_WAIT_POLICY=PASSIVE
for d in "1.0 1.0" "0.6 1.1" "0.7 0.9" "1.0 0.9" "1.4 1.0" "0.6 0.6" "1.0 0.6" "1.0 1.4"; do
  set -- $d
  ~/lf-devvenv/bin/legforge evaluate --policy custom_quadruped-2d --set thigh_length_scale=$1 --set shank_length_scale=$2 --adapt 5 --episodes 100 --json > ~/legforge-runs/joints-$1-$2.json
done
