#!/bin/bash
# The ANYmal B meta-policy under the relief lift against the aims at the nominal design
# (MODELS.md, "Where the meta-policies stand against their aims"), each after the
# scoring's 5 adaptation updates: run from the repository root with the candidate's path,
#   lab/anymal_b-relief/eval.sh lab/anymal_b-relief/both-stages-mean17-34.pt NAME
# writes lab/anymal_b-relief/evaluations/NAME-<terrain>[-seed1].json.
set -e
P=$1; NAME=$2; OUT=lab/anymal_b-relief/evaluations
mkdir -p $OUT
ev() { legforge evaluate --policy "$P" --adapt 5 --json "$@"; }
ev --terrain steps:mid --episodes 400 > $OUT/$NAME-steps.json
ev --terrain steps:mid --episodes 400 --seed 1 > $OUT/$NAME-steps-seed1.json
ev --terrain hills:mid --episodes 200 > $OUT/$NAME-hills.json
ev --episodes 100 > $OUT/$NAME-flat.json
ev --terrain hills:hard --episodes 100 > $OUT/$NAME-hillshard.json
ev --terrain steps:hard --episodes 100 > $OUT/$NAME-stepshard.json
