#!/bin/bash
# The paper matrix's remaining pieces, in the order REPRODUCTION.md ("The experiments so far")
# names them. reproduce skips a finished job and resumes a killed one, so this script can be
# run again and again until everything is done; run it from a worktree that does not change
# under it, e.g.
#   LEGFORGE=~/lf-venv/bin/legforge PAPER=~/lf-stable/paper/experiments nohup paper/scripts/next.sh &
set -e
L=${LEGFORGE:-legforge}
PY=${PYTHON:-$(dirname "$(command -v "$L")")/python}
P=${PAPER:-paper/experiments}
OUT=${OUT:-~/legforge-runs/paper}
export OMP_WAIT_POLICY=PASSIVE
maps() { $L reproduce "$P" --only "$1" --no-runs --out "$OUT"; }
quick() { $L reproduce "$P" --only "$1" --quick --out "$OUT"; }
# 4-D and ANYmal B at a stated smaller budget, 15 generations of 35: the 4-D flat C_tau
# search at the paper's 30 stood within 1.7% of its final best from its 4th generation
# (REPRODUCTION.md), inside its verdict's interval; the verdict checks every answer.
small() { $L reproduce "$P" --only "$1" --quick --budget 15x35 --out "$OUT"; }
maps 2d_C_v_steps_mid
quick 2d_C_tau_flat
quick 2d_C_p_flat
for f in 2d_C_v_hills_hard 2d_C_tau_hills_hard 2d_C_p_hills_hard \
  2d_C_v_steps_hard 2d_C_tau_steps_hard 2d_C_p_steps_hard; do
  quick $f
done
maps 2d_C_v_hills_easy
maps 2d_C_v_steps_easy
maps anymal_b_torque
small '4d_*'
small 'anymal_b_*'
# ANYmal B's torque ranking is the 5 ms physics step's (REPRODUCTION.md, "Does the 5 ms
# physics step resolve the costs?"): its verdict's designs again at 1 ms, on the same seeds.
R=$(dirname "$0")/../power-resolution
"$PY" "$R/verdict_at.py" "$OUT/runs/anymal_b_torque-quick" --out "$R"
