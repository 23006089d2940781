#!/bin/bash
# The 4-D meta-policy walking an optimum, the nominal design and each half of the change
# (lengths alone, gears alone): RMS torque and speed per joint, power, after the paper's
# U = 5 adaptation, 100 episodes of 20 s, seed 0 (REPRODUCTION.md). Each argument is a
# design "thigh shank hip_gear knee_gear"; with none, the flat C_tau set. The flat C_p set:
#   run4d.sh "1.0 1.0 5.6 8.0" "0.99 0.73 6.8 7.02" "0.99 0.73 5.6 8.0" "1.0 1.0 6.8 7.02"
# TERRAIN=hills:mid walks another terrain than flat (its files are named joints4d-hills-mid-...);
# EPISODE_S=5 episodes of another length than 20 s (files joints4d-5s-...), the paper's 250 steps.
export OMP_WAIT_POLICY=PASSIVE
[ $# -gt 0 ] || set -- "1.0 1.0 5.6 8.0" "0.6 0.8 3.0 9.06" "0.6 0.8 5.6 8.0" "1.0 1.0 3.0 9.06"
terrain=${TERRAIN:-flat}
seconds=${EPISODE_S:-20}
name=joints4d-$([ "$terrain" = flat ] || echo "${terrain/:/-}-")$([ "$seconds" = 20 ] || echo "${seconds}s-")
for d in "$@"; do
  set -- $d
  legforge evaluate --policy custom_quadruped-4d --set thigh_length_scale=$1 \
    --set shank_length_scale=$2 --set hip_gear_ratio=$3 --set knee_gear_ratio=$4 \
    --terrain "$terrain" --adapt 5 --episodes 100 --seconds "$seconds" --json > "$name$1-$2-$3-$4.json"
done
