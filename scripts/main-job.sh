#!/usr/bin/env bash
# `make run`: the main job. A short demonstration of the simulated robot, then the
# paper's single-arm experiment (section 3.1) with the curious explorer for 4000
# transitions, then its figures.
set -euo pipefail
BUILD=${1:-build}
OUT=runs/single-arm-curious-seed1

"$BUILD/curious" demo
mkdir -p runs
if [ -e "$OUT/summary.json" ]; then
  echo "replacing the previous main-job run in $OUT"
fi
"$BUILD/curious" explore --experiment single-arm --explorer curious --transitions 4000 \
  --seed 1 --out "$OUT" --overwrite
"$BUILD/curious" report "$OUT" >/dev/null
echo "figures: $OUT/figures/ (coverage.png, distributions.png, reward_decay.png, mdp.png)"
