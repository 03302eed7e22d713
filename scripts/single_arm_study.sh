#!/usr/bin/env bash
# The paper's comparison of explorers on the single arm (section 3.1, Figures 4-5): curious
# for 4000 transitions, least-tried and random until every state-action has been tried (at
# most --cap transitions), over seeds; then first full coverage per explorer with medians,
# quartiles and a bootstrap interval of the curious/least-tried ratio, and the comparison
# figures. --spec runs another one-agent spec the same way (MuJoCo's humanoid arm,
# experiments/mujoco-humanoid-arm.yaml); its runs carry the spec's name.
#   bash scripts/single_arm_study.sh [options] BUILD_DIR OUT_DIR
# Options:
#   --spec FILE           run this one-agent spec (`curious explore --spec FILE`) instead of
#                         the shipped single-arm experiment, e.g. experiments/mujoco-humanoid-arm.yaml
#   --curious-until-covered  curious too runs until covered (at most --cap), not --transitions
#   --seeds N | "LIST"    N: seeds 1..N (default 10); LIST: seeds and ranges, "1 4 7-9"
#   --explorers "LIST"    of curious least-tried random (default all three)
#   --ties "LIST"         state-graph tie rule(s): random, index, reciprocal, balanced (default random)
#   --imperfection "LIST" robot imperfection scale(s), e.g. "0 1 3" (default 1)
#   --transitions N       curious run length (default 4000)
#   --cap N               until-covered runs stop at N at the latest (default 20000)
#   --jobs N              runs at a time (default: the number of cores)
#   --manifest-only       write OUT_DIR/manifest.txt and stop
#   --slurm               write OUT_DIR/study.sbatch (a job array) instead of running
#   --stats-only          run nothing; statistics and figures of the finished runs
# Run directories: OUT_DIR/EXPLORER-ties_TIES-impX-seedS, e.g. curious-ties_random-imp1-seed3.
# A finished run (summary.json with "interrupted": false) is not run again, so the same
# command with more seeds extends a study. Statistics: OUT_DIR/study.md and study.json
# (scripts/study_stats.py); figures: OUT_DIR/figures/ties_TIES-impX/; logs: OUT_DIR/logs/.
# Exit: 0, 1 when a run failed or is unfinished, 2 on bad arguments.
set -euo pipefail
PROG=single_arm_study
# shellcheck source=study_lib.sh source-path=SCRIPTDIR
source "$(dirname "${BASH_SOURCE[0]}")/study_lib.sh"

SEED_SPEC=10
explorers_spec="curious least-tried random"
imperfection_spec=1
transitions=4000
cap=20000
spec=""
curious_until_covered=0
positional=()
while (($#)); do
  case $1 in
    --explorers) need_value "$@"; explorers_spec=$2; shift 2 ;;
    --imperfection) need_value "$@"; imperfection_spec=$2; shift 2 ;;
    --transitions) need_value "$@"; transitions=$(parse_count "$1" "$2") || exit 2; shift 2 ;;
    --cap) need_value "$@"; cap=$(parse_count "$1" "$2") || exit 2; shift 2 ;;
    --spec) need_value "$@"; spec=$2; shift 2 ;;
    --curious-until-covered) curious_until_covered=1; shift ;;
    -h | --help) print_usage "$0"; exit 0 ;;
    --) shift; positional+=("$@"); break ;;
    -*)
      if common_option "$@"; then shift "$CONSUMED"; else usage_error "unknown option $1"; fi ;;
    *) positional+=("$1"); shift ;;
  esac
done
((${#positional[@]} == 2)) || usage_error "usage: single_arm_study.sh [options] BUILD_DIR OUT_DIR (--help)"
parse_seeds "$SEED_SPEC"
parse_choices --explorers "$explorers_spec" curious least-tried random
explorers=("${CHOICES[@]}")
parse_choices --ties "$TIES_SPEC" random index reciprocal balanced
ties_rules=("${CHOICES[@]}")
parse_imperfections "$imperfection_spec"
# The experiment: its flag for `curious explore`, and its name, which every run's
# summary.json carries and study_stats.py checks.
experiment=(--experiment single-arm)
stats_name=()
if [[ -n $spec ]]; then
  [[ -f $spec && -r $spec ]] || usage_error "--spec: $spec: no such file"
  spec=$(cd "$(dirname "$spec")" && pwd)/$(basename "$spec")
  name=$("$PY" -c 'import sys, yaml; n = yaml.safe_load(open(sys.argv[1]))["name"]; assert isinstance(n, str) and n; print(n)' \
    "$spec" 2>/dev/null) || usage_error "--spec: $spec: no top-level name"
  experiment=(--spec "$spec")
  stats_name=(--experiment "$name")
fi

study_init "${positional[0]}" "${positional[1]}"
for ties in "${ties_rules[@]}"; do
  for imp in "${IMPERFECTIONS[@]}"; do
    group="ties_$ties-imp$imp"
    for seed in "${SEEDS[@]}"; do
      for explorer in "${explorers[@]}"; do
        if [[ $explorer == curious ]] && ((!curious_until_covered)); then
          length=(--transitions "$transitions")
        else
          length=(--transitions "$cap" --until-covered)
        fi
        add_run "$group" "$explorer-$group-seed$seed" "${experiment[@]}" \
          --explorer "$explorer" --seed "$seed" "${length[@]}" --ties "$ties" \
          --imperfection "$imp"
      done
    done
  done
done
study_finish single-arm --cap "$cap" "${stats_name[@]}"
