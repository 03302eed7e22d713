#!/usr/bin/env bash
# Does the learned model plan around unpredictable regions (paper section 3.2.1, issue 13)?
# Explores with the curious agent in the worlds where such regions exist, then compares the
# planners on every model of a world at once:
#   - table:      the table experiment (the torso wanders while the right arm is planned);
#   - moving-box: the single arm with a box that moves on its own.
#   bash scripts/planner_study.sh [options] BUILD_DIR OUT_DIR
# Options:
#   --seeds N | "LIST"     exploration seeds (default 3): N means 1..N; LIST "1 4 7-9"
#   --experiments "LIST"   of table moving-box (default both)
#   --transitions N        transitions of each agent (default 18000, the table study's)
#   --trials N             start/goal pairs per model (default 100)
#   --costs "LIST"         mdp's extra off-plan costs for the trade-off (default "0.3 1 3 10")
#   --jobs N               explorations at a time (default: the number of cores)
# Runs: OUT_DIR/EXPERIMENT/curious-seedS (a finished run is not run again, so the same
# command with more seeds extends the study); comparisons: OUT_DIR/planners-EXPERIMENT/
# (planners.md, planners.json, planners.png, planner_tradeoff.png), each made by
#   curious compare-planners --model RUN... --agent right_arm --trials N --seed 1
#     --off-plan-costs C,... --out OUT_DIR/planners-EXPERIMENT
# Logs: OUT_DIR/logs/. Exit: 0, 1 when a run or a comparison failed, 2 on bad arguments.
set -euo pipefail
PROG=planner_study
# shellcheck source=study_lib.sh source-path=SCRIPTDIR
source "$(dirname "${BASH_SOURCE[0]}")/study_lib.sh"

SEED_SPEC=3
experiments_spec="table moving-box"
transitions=18000
trials=100
costs_spec="0.3 1 3 10"
MODE=run
positional=()
while (($#)); do
  case $1 in
    --experiments) need_value "$@"; experiments_spec=$2; shift 2 ;;
    --transitions) need_value "$@"; transitions=$(parse_count "$1" "$2") || exit 2; shift 2 ;;
    --trials) need_value "$@"; trials=$(parse_count "$1" "$2") || exit 2; shift 2 ;;
    --costs) need_value "$@"; costs_spec=$2; shift 2 ;;
    -h | --help) print_usage "$0"; exit 0 ;;
    --) shift; positional+=("$@"); break ;;
    --seeds | --jobs)
      common_option "$@"; shift "$CONSUMED" ;;
    -*) usage_error "unknown option $1" ;;
    *) positional+=("$1"); shift ;;
  esac
done
((${#positional[@]} == 2)) || usage_error "usage: planner_study.sh [options] BUILD_DIR OUT_DIR (--help)"
parse_seeds "$SEED_SPEC"
parse_choices --experiments "$experiments_spec" table moving-box
experiments=("${CHOICES[@]}")
split_words "$costs_spec"
costs=()
for c in "${WORDS[@]}"; do
  [[ $c =~ ^[0-9]+(\.[0-9]+)?$ ]] || usage_error "--costs: '$c' is not a number"
  # compare-planners' range, checked before hours of exploring rather than after.
  awk -v c="$c" 'BEGIN { exit !(c > 0 && c <= 100) }' ||
    usage_error "--costs: '$c' is not in (0, 100]"
  costs+=("$c")
done

study_init "${positional[0]}" "${positional[1]}"
for experiment in "${experiments[@]}"; do
  for seed in "${SEEDS[@]}"; do
    add_run "$experiment" "$experiment/curious-seed$seed" --experiment "$experiment" \
      --explorer curious --seed "$seed" --transitions "$transitions" --ties random
  done
done
mkdir -p "$OUT/table" "$OUT/moving-box"
printf '%s\n' "${MANIFEST_LINES[@]}" >"$OUT/manifest.txt"
command -v parallel >/dev/null ||
  { echo "$PROG: GNU parallel is missing (bash scripts/install-deps.sh)" >&2; exit 1; }
failed=0
parallel --will-cite --jobs "${JOBS:-$(nproc)}" --halt never --joblog "$OUT/logs/joblog.txt" \
  <"$OUT/manifest.txt" || failed=1

cost_list=$(IFS=,; echo "${costs[*]}")
for experiment in "${experiments[@]}"; do
  models=()
  for seed in "${SEEDS[@]}"; do
    dir="$OUT/$experiment/curious-seed$seed"
    if bash "$STUDY_SCRIPTS/study_run.sh" --finished "$dir" >/dev/null; then
      models+=(--model "$dir")
    else
      echo "$PROG: $dir is not finished (logs in $OUT/logs); left out" >&2
      failed=1
    fi
  done
  ((${#models[@]})) || continue
  args=(compare-planners "${models[@]}" --agent right_arm --trials "$trials" --seed 1
        --out "$OUT/planners-$experiment")
  ((${#costs[@]})) && args+=(--off-plan-costs "$cost_list")
  echo "$PROG: curious ${args[*]}" >&2
  if "$CURIOUS" "${args[@]}" >"$OUT/logs/planners-$experiment.log" 2>&1; then
    cat "$OUT/planners-$experiment/planners.md"
  else
    echo "$PROG: compare-planners failed for $experiment (log: $OUT/logs/planners-$experiment.log)" >&2
    failed=1
  fi
done
exit "$failed"
