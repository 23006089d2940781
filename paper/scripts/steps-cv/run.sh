#!/bin/bash
# the meta-policy walking the hard-steps C_v, C_tau and C_p designs after the paper's U = 5 adaptation:
# tracking, falls, joint torques and speeds, power; 100 episodes of 20 s on hard steps, seed 0
# (the map's optimum (0.8, 1.2) and nominal were measured with the same command in ../steps-why)
export OMP_WAIT_POLICY=PASSIVE
LF=${LF:-legforge}
mkdir -p ~/steps-cv
for d in "$@"; do
  set -- $d
  $LF evaluate --policy custom_quadruped-2d-relief --set thigh_length_scale=$1 --set shank_length_scale=$2 --terrain steps:hard --adapt 5 --episodes 100 --json > ~/steps-cv/$1-$2.json
done
echo done
