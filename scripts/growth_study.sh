#!/usr/bin/env bash
# Growing the state space (issue 16): for each scene (alone: the single-arm experiment;
# table: the table experiment, its right arm compared) and each seed, three state spaces
# of the right arm explored for the same robot time (--robot-seconds BUDGET):
#   fixed3  the paper's 3^4 lattice (25/50/75 %);
#   fixed4  a finer 4^4 lattice (20/40/60/80 %);
#   grown   the 3^4 lattice growing (agents.right_arm.grow: true, the defaults).
# Then every model plans to the same random valid targets
# (`curious plan --target random --trials TRIALS --seed 101`, tolerance 5 degrees),
# written as plan_target.json in the run. Statistics and figures:
# scripts/growth_study_stats.py OUT_DIR. A finished run or plan is not made again.
#   bash scripts/growth_study.sh CURIOUS OUT_DIR ["SCENES"] ["SEEDS"] [BUDGET_S] [TRIALS]
#   e.g. bash scripts/growth_study.sh build-study/curious runs/growth "alone table" "1 2 3" 10800 50
set -euo pipefail
curious=${1:?usage: growth_study.sh CURIOUS OUT_DIR [SCENES] [SEEDS] [BUDGET_S] [TRIALS]}
out=${2:?usage: growth_study.sh CURIOUS OUT_DIR [SCENES] [SEEDS] [BUDGET_S] [TRIALS]}
scenes=${3:-alone table}
seeds=${4:-1 2 3}
budget=${5:-10800}
trials=${6:-50}
[ -x "$curious" ] || { echo "growth_study.sh: '$curious' is not an executable" >&2; exit 2; }
mkdir -p "$out"
for scene in $scenes; do
  case $scene in
    alone) experiment=single-arm ;;
    table) experiment=table ;;
    *) echo "growth_study.sh: unknown scene '$scene' (known: alone, table)" >&2; exit 2 ;;
  esac
  for method in fixed3 fixed4 grown; do
    case $method in
      fixed3) extra=() ;;
      fixed4) extra=(--set 'agents.right_arm.lattice=[0.2, 0.4, 0.6, 0.8]') ;;
      grown) extra=(--set 'agents.right_arm.grow=true') ;;
    esac
    for seed in $seeds; do
      run="$out/$scene-$method-seed$seed"
      if ! grep -q '"interrupted": false' "$run/summary.json" 2>/dev/null; then
        "$curious" explore --experiment "$experiment" "${extra[@]}" --seed "$seed" \
          --robot-seconds "$budget" --transitions 1000000 --out "$run" --overwrite \
          --no-progress >/dev/null
      fi
      if [ ! -s "$run/plan_target.json" ]; then
        "$curious" plan --model "$run" --agent right_arm --target random --trials "$trials" \
          --seed 101 >"$run/plan_target.json.tmp"
        mv "$run/plan_target.json.tmp" "$run/plan_target.json"
      fi
      echo "$scene $method seed=$seed done"
    done
  done
done
