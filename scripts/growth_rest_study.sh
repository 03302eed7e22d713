#!/usr/bin/env bash
# Targets where the lattice is blind (issue 16): the study's models (scripts/growth_study.sh)
# plan to N places where the arm of an independent run came to rest blocked, far from
# every lattice sample (scripts/rest_targets.py on TARGET_DIR/SCENE-seed9, drawn with seed
# 1), each from its own random valid start (`curious plan --target "q1 q2 q3 q4" --trials 1
# --seed 200+i`). Writes plan_rest.jsonl into every run (one `plan` result per line; a
# target the validity check refuses is left out and counted on stderr). A run that has
# it is not planned again.
#   bash scripts/growth_rest_study.sh CURIOUS STUDY_DIR TARGET_DIR [N] ["SCENES"]
#   e.g. bash scripts/growth_rest_study.sh build-study/curious runs/growth runs/growth-targets 30
set -euo pipefail
curious=${1:?usage: growth_rest_study.sh CURIOUS STUDY_DIR TARGET_DIR [N] [SCENES]}
study=${2:?usage: growth_rest_study.sh CURIOUS STUDY_DIR TARGET_DIR [N] [SCENES]}
targets_dir=${3:?usage: growth_rest_study.sh CURIOUS STUDY_DIR TARGET_DIR [N] [SCENES]}
n=${4:-30}
scenes=${5:-alone table}
here=$(cd "$(dirname "$0")" && pwd)
for scene in $scenes; do
  list="$study/rest_targets_$scene.txt"
  /usr/bin/python3 "$here/rest_targets.py" "$targets_dir/$scene-seed9" right_arm "$n" 1 >"$list"
  for run in "$study/$scene"-*-seed*; do
    [ -s "$run/plan_rest.jsonl" ] && continue
    : >"$run/plan_rest.jsonl.tmp"
    i=0
    refused=0
    while read -r target; do
      if ! "$curious" plan --model "$run" --agent right_arm --target "$target" --trials 1 \
        --seed $((200 + i)) >"$run/plan_one.json" 2>"$run/plan_one.err"; then
        refused=$((refused + 1))
        echo "$run: target $i refused: $(cat "$run/plan_one.err")" >&2
      else
        tr -d '\n' <"$run/plan_one.json" >>"$run/plan_rest.jsonl.tmp"
        echo >>"$run/plan_rest.jsonl.tmp"
      fi
      i=$((i + 1))
    done <"$list"
    rm -f "$run/plan_one.json" "$run/plan_one.err"
    mv "$run/plan_rest.jsonl.tmp" "$run/plan_rest.jsonl"
    echo "$run: $((i - refused)) of $i targets planned"
  done
done
