#!/bin/bash
# after stage 2: the means and their figures at the nominal design
while pgrep -f "train examples/train_reptile_4d_relief_steps" >/dev/null; do sleep 20; done
export OMP_WAIT_POLICY=PASSIVE
L=~/lf-venv/bin/legforge
R=~/legforge-runs
S1=$R/reptile-4d-relief/run/checkpoints; S2=$R/reptile-4d-relief-steps/run/checkpoints
$L average $(for i in $(seq 17 34); do echo $S2/model_$i.pt; done) --out $R/4d-s2-mean17-34.pt
$L average $(for i in $(seq 17 34); do echo $S1/model_$i.pt $S2/model_$i.pt; done) --out $R/4d-both-mean17-34.pt
for P in $S2/model_34.pt $R/4d-s2-mean17-34.pt $R/4d-both-mean17-34.pt; do
  n=$(basename $P .pt)
  $L evaluate --policy $P --terrain steps:mid --episodes 400 --json > $R/eval-4d-$n-steps.json
done
for P in $R/4d-both-mean17-34.pt $R/4d-s2-mean17-34.pt $S2/model_34.pt; do
  n=$(basename $P .pt)
  $L evaluate --policy $P --terrain hills:mid --episodes 200 --json > $R/eval-4d-$n-hills.json
done
P=$R/4d-both-mean17-34.pt
$L evaluate --policy $P --episodes 100 --json > $R/eval-4d-both-flat.json
$L evaluate --policy $P --terrain hills:hard --episodes 100 --json > $R/eval-4d-both-hillshard.json
$L evaluate --policy $P --terrain steps:hard --episodes 100 --json > $R/eval-4d-both-stepshard.json
echo done
