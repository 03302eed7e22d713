#!/usr/bin/env bash
# `make run`: the main job. A short demonstration of the simulated robot, then the
# paper's single-arm experiment (section 3.1) with the curious explorer for 4000
# transitions (TRANSITIONS, for a quicker look), then its figures, into runs/ of the current
# directory.
#   bash scripts/main-job.sh [BUILD_DIR] [TRANSITIONS]
set -euo pipefail
BUILD=${1:-build}
TRANSITIONS=${2:-4000}
OUT=runs/single-arm-curious-seed1

"$BUILD/curious" demo
mkdir -p runs
if [ -e "$OUT/summary.json" ]; then
  echo "replacing the previous main-job run in $OUT"
fi
"$BUILD/curious" explore --experiment single-arm --explorer curious --transitions "$TRANSITIONS" \
  --seed 1 --out "$OUT" --overwrite
"$BUILD/curious" report "$OUT" >/dev/null
echo "figures: $OUT/figures/ (coverage.png, distributions.png, reward_decay.png, mdp.png)"
