#!/usr/bin/env bash
# The run database's cost: a 4000-transition single-arm run by a build without the
# database (8217cc9) and one with it, alternately, three pairs (docs/results.md).
# Alternating, one at a time: wall, user and system seconds of each build.
set -u
OLD=${1:?usage: db_overhead.sh CURIOUS_WITHOUT_DB CURIOUS_WITH_DB [OUT]}; NEW=${2:?}; D=${3:-/tmp/db_overhead}; rm -rf $D; mkdir -p $D
for pair in 1 2 3; do
  for which in old new; do
    bin=$OLD; [ $which = new ] && bin=$NEW
    /usr/bin/time -f "%e %U %S" $bin explore --transitions 4000 --seed 1 --no-progress --out $D/$which$pair >/dev/null 2>$D/$which$pair.time
    echo "pair $pair $which: $(tail -1 $D/$which$pair.time) (wall user sys)"
  done
done
