#!/bin/bash
# the meta-policy walking the hard-hills C_tau designs after the paper's U = 5 adaptation:
# tracking, falls, joint torques and speeds, power; 100 episodes of 20 s on hard hills, seed 0
export OMP_WAIT_POLICY=PASSIVE
LF=${LF:-legforge}
mkdir -p ~/hills-tau
for d in "0.74 0.92" "1 1" "0.8 0.8" "0.6 1.06" "1.07 0.75" "1 0.7"; do
  set -- $d
  $LF evaluate --policy custom_quadruped-2d-relief --set thigh_length_scale=$1 --set shank_length_scale=$2 --terrain hills:hard --adapt 5 --episodes 100 --json > ~/hills-tau/$1-$2.json
done
echo done
