#!/bin/bash
# the hard-hills designs with their own controllers: tracking, falls, joint torques and speeds,
# power; 100 episodes of 20 s on hard hills, seed 0
export OMP_WAIT_POLICY=PASSIVE
LF=${LF:-legforge}
V=~/legforge-runs/paper/maps/custom_quadruped-hills-hard-seed0/verify

for d in "0.8 0.8" "1 1" "1.4 1.4"; do
  set -- $d
  $LF evaluate --policy $V/$1-$2/checkpoints/last.pt --set thigh_length_scale=$1 --set shank_length_scale=$2 --terrain hills:hard --episodes 100 --json > ~/hills-why/$1-$2.json
done
echo done
