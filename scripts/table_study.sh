#!/usr/bin/env bash
# The paper's table experiment (section 3.2, Figures 8-10): three agents (torso and both
# arms) at the work table, each for 18 000 transitions, curious against random, over seeds
# and agent schedules; then each arm's near-table share per explorer with medians,
# quartiles and a bootstrap interval of the curious-random difference, wall time per run,
# and the comparison figures.
#   bash scripts/table_study.sh [options] BUILD_DIR OUT_DIR
# Options:
#   --seeds N | "LIST"    N: seeds 1..N (default 5); LIST: seeds and ranges, "1 4 7-9"
#   --schedules "LIST"    of lockstep async (default both)
#   --ties "LIST"         state-graph tie rule(s): random, index, reciprocal, balanced (default random)
#   --transitions N       transitions of each agent (default 18000)
#   --jobs N              runs at a time (default: the number of cores)
#   --manifest-only       write OUT_DIR/manifest.txt and stop
#   --slurm               write OUT_DIR/study.sbatch (a job array) instead of running
#   --stats-only          run nothing; statistics and figures of the finished runs
# Run directories: OUT_DIR/EXPLORER-SCHEDULE-ties_TIES-seedS, e.g.
# curious-async-ties_random-seed2. A finished run (summary.json with "interrupted": false)
# is not run again, so the same command with more seeds extends a study. Statistics:
# OUT_DIR/study.md and study.json (scripts/study_stats.py); figures:
# OUT_DIR/figures/SCHEDULE-ties_TIES/; logs: OUT_DIR/logs/.
# Exit: 0, 1 when a run failed or is unfinished, 2 on bad arguments.
set -euo pipefail
PROG=table_study
# shellcheck source=study_lib.sh source-path=SCRIPTDIR
source "$(dirname "${BASH_SOURCE[0]}")/study_lib.sh"

SEED_SPEC=5
schedules_spec="lockstep async"
transitions=18000
positional=()
while (($#)); do
  case $1 in
    --schedules) need_value "$@"; schedules_spec=$2; shift 2 ;;
    --transitions) need_value "$@"; transitions=$(parse_count "$1" "$2") || exit 2; shift 2 ;;
    -h | --help) print_usage "$0"; exit 0 ;;
    --) shift; positional+=("$@"); break ;;
    -*)
      if common_option "$@"; then shift "$CONSUMED"; else usage_error "unknown option $1"; fi ;;
    *) positional+=("$1"); shift ;;
  esac
done
((${#positional[@]} == 2)) || usage_error "usage: table_study.sh [options] BUILD_DIR OUT_DIR (--help)"
parse_seeds "$SEED_SPEC"
parse_choices --schedules "$schedules_spec" lockstep async
schedules=("${CHOICES[@]}")
parse_choices --ties "$TIES_SPEC" random index reciprocal balanced
ties_rules=("${CHOICES[@]}")

study_init "${positional[0]}" "${positional[1]}"
for schedule in "${schedules[@]}"; do
  for ties in "${ties_rules[@]}"; do
    group="$schedule-ties_$ties"
    for seed in "${SEEDS[@]}"; do
      for explorer in curious random; do
        add_run "$group" "$explorer-$group-seed$seed" --experiment table \
          --explorer "$explorer" --seed "$seed" --transitions "$transitions" \
          --ties "$ties" --schedule "$schedule"
      done
    done
  done
done
study_finish table
