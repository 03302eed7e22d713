#!/usr/bin/env bash
# Connectivity (paper section 4.1, issue 15): the single arm's curious agent with k
# actions per state, for each k in KS and each seed, until every state-action was tried
# (at most CAP transitions); then the learned model as a planner on the same start/goal
# pairs for every run (`curious plan --trials TRIALS --seed 1`). Statistics:
# scripts/k_study_stats.py OUT_DIR. A finished run or plan is not made again.
#   bash scripts/k_study.sh BUILD_DIR OUT_DIR ["KS"] ["SEEDS"] [CAP] [TRIALS]
#   e.g. bash scripts/k_study.sh build runs/k-study "2n 12 2^n" "1 2 3 4 5" 8000 30
set -euo pipefail
build=${1:?usage: k_study.sh BUILD_DIR OUT_DIR [KS] [SEEDS] [CAP] [TRIALS]}
out=${2:?usage: k_study.sh BUILD_DIR OUT_DIR [KS] [SEEDS] [CAP] [TRIALS]}
ks=${3:-2n 12 2^n}
seeds=${4:-1 2 3 4 5}
cap=${5:-8000}
trials=${6:-30}
mkdir -p "$out"
for k in $ks; do
  for seed in $seeds; do
    name=$k; [ "$k" = "2^n" ] && name=2pown
    run="$out/k$name-seed$seed"
    if ! grep -q '"interrupted": false' "$run/summary.json" 2>/dev/null; then
      "$build/curious" explore --experiment single-arm --k "$k" --seed "$seed" --until-covered \
        --transitions "$cap" --out "$run" --overwrite --no-progress >/dev/null
    fi
    if [ ! -s "$run/plan.json" ]; then
      "$build/curious" plan --model "$run" --trials "$trials" --seed 1 >"$run/plan.json.tmp"
      mv "$run/plan.json.tmp" "$run/plan.json"
    fi
    echo "k=$k seed=$seed done"
  done
done
