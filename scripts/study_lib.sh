# shellcheck shell=bash disable=SC2016,SC2034
# Shared by scripts/single_arm_study.sh and scripts/table_study.sh; sourced, not run.
# A study is a manifest (OUT/manifest.txt, one complete shell command per run, each
# skipping itself when its run is finished: scripts/study_run.sh) that is run by GNU
# parallel, or by a Slurm job array (--slurm), followed by scripts/study_stats.py and
# `curious report` per group of comparable runs.
# The sourcing script sets PROG (its name, for messages) before calling anything here.

STUDY_SCRIPTS=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
PY=/usr/bin/python3  # Debian's interpreter, the one with numpy

usage_error() {
  echo "$PROG: $*" >&2
  exit 2
}

# print_usage SCRIPT: the script's header comment is its documentation.
print_usage() {
  sed -n '2,/^[^#]/{/^#/{s/^# \{0,1\}//;p}}' "$1"
}

# split_words TEXT: WORDS = TEXT split on blanks and commas ("1 2 3", "1,2,3").
split_words() {
  local IFS=$' \t\n,'
  read -r -d '' -a WORDS <<<"$1" || true
}

is_uint() { [[ $1 =~ ^[0-9]+$ ]]; }

# need_value OPTION ARGS...: OPTION must be followed by a value.
need_value() {
  (($# >= 2)) || usage_error "$1 needs a value"
}

# parse_count OPTION VALUE: a positive integer, echoed without leading zeros.
parse_count() {
  if ! is_uint "$2" || (( 10#$2 == 0 )); then usage_error "$1: '$2' is not a positive integer"; fi
  echo $(( 10#$2 ))
}

# parse_seeds SPEC: SEEDS = the seeds. A lone number N means seeds 1..N; otherwise a list
# of seeds and ranges A-B ("1 2 5-8"), so one seed alone is written "7-7".
parse_seeds() {
  local spec=$1 w a b s
  split_words "$spec"
  SEEDS=()
  ((${#WORDS[@]})) || usage_error "--seeds: empty seed list"
  if ((${#WORDS[@]} == 1)) && is_uint "${WORDS[0]}"; then
    local n
    n=$(parse_count --seeds "${WORDS[0]}")
    for ((s = 1; s <= n; s++)); do SEEDS+=("$s"); done
    return
  fi
  declare -A seen=()
  for w in "${WORDS[@]}"; do
    if is_uint "$w"; then
      a=$((10#$w)) b=$((10#$w))
    elif [[ $w =~ ^([0-9]+)-([0-9]+)$ ]]; then
      a=$((10#${BASH_REMATCH[1]})) b=$((10#${BASH_REMATCH[2]}))
      ((a <= b)) || usage_error "--seeds: range '$w' runs backwards"
    else
      usage_error "--seeds: '$w' is not a seed or a range A-B"
    fi
    for ((s = a; s <= b; s++)); do
      [[ -z ${seen[$s]:-} ]] || usage_error "--seeds: seed $s given twice"
      seen[$s]=1
      SEEDS+=("$s")
    done
  done
}

# parse_choices OPTION LIST ALLOWED...: CHOICES = the words of LIST, each one of ALLOWED,
# none twice.
parse_choices() {
  local option=$1 list=$2 w a ok
  shift 2
  split_words "$list"
  CHOICES=()
  ((${#WORDS[@]})) || usage_error "$option: empty list (one or more of: $*)"
  declare -A seen=()
  for w in "${WORDS[@]}"; do
    ok=0
    for a in "$@"; do [[ $w == "$a" ]] && ok=1; done
    ((ok)) || usage_error "$option: '$w' is not one of: $*"
    [[ -z ${seen[$w]:-} ]] || usage_error "$option: '$w' given twice"
    seen[$w]=1
    CHOICES+=("$w")
  done
}

# parse_imperfections LIST: IMPERFECTIONS = the non-negative numbers of LIST in %g form,
# so that "1" and "1.0" name the same run directory.
parse_imperfections() {
  local w v
  split_words "$1"
  IMPERFECTIONS=()
  ((${#WORDS[@]})) || usage_error "--imperfection: empty list"
  declare -A seen=()
  for w in "${WORDS[@]}"; do
    [[ $w =~ ^([0-9]+(\.[0-9]*)?|\.[0-9]+)$ ]] ||
      usage_error "--imperfection: '$w' is not a non-negative number"
    v=$(LC_ALL=C printf '%g' "$w")
    [[ -z ${seen[$v]:-} ]] || usage_error "--imperfection: '$w' given twice"
    seen[$v]=1
    IMPERFECTIONS+=("$v")
  done
}

# Options both studies take. Defaults; the caller may change them before parsing.
SEED_SPEC=""
TIES_SPEC=random
JOBS=""
MODE=run
CONSUMED=0

# common_option ARGS...: handles "$1" when it is a shared option and sets CONSUMED to the
# number of words it took; returns 1 for anything else.
common_option() {
  case $1 in
    --seeds) need_value "$@"; SEED_SPEC=$2; CONSUMED=2 ;;
    --ties) need_value "$@"; TIES_SPEC=$2; CONSUMED=2 ;;
    --jobs) need_value "$@"; JOBS=$(parse_count --jobs "$2") || exit 2; CONSUMED=2 ;;
    --slurm | --manifest-only | --stats-only)
      [[ $MODE == run ]] || usage_error "$1: only one of --slurm, --manifest-only, --stats-only"
      MODE=${1#--}; CONSUMED=1 ;;
    *) return 1 ;;
  esac
}

# study_init BUILD_DIR OUT_DIR: checks the binary, makes OUT (and OUT/logs) and starts an
# empty manifest. Paths in the manifest are absolute so that it runs from anywhere.
study_init() {
  local build=$1 out=$2
  [[ -x $build/curious && -f $build/curious ]] || usage_error "$build/curious: no such executable (build first)"
  mkdir -p "$out/logs" || usage_error "$out: cannot create it"
  OUT=$(cd "$out" && pwd)
  CURIOUS=$(cd "$build" && pwd)/curious
  RUN_NAMES=()
  RUN_GROUPS=()
  MANIFEST_LINES=()
}

# add_run GROUP NAME EXPLORE_ARGS...: one manifest line, running `curious explore
# EXPLORE_ARGS` into OUT/NAME. Runs of one GROUP are comparable and share figures.
add_run() {
  local group=$1 name=$2 line
  shift 2
  local dir="$OUT/$name"
  printf -v line '%q ' bash "$STUDY_SCRIPTS/study_run.sh" "$dir" -- \
    "$CURIOUS" explore "$@" --out "$dir" --overwrite --no-progress
  MANIFEST_LINES+=("${line% }")
  RUN_NAMES+=("$name")
  RUN_GROUPS+=("$group")
}

# write_sbatch EXPERIMENT: OUT/study.sbatch, one array task per manifest line.
write_sbatch() {
  local n=${#MANIFEST_LINES[@]} file="$OUT/study.sbatch"
  {
    echo "#!/usr/bin/env bash"
    echo "# The $1 study of $OUT as a Slurm job array, one task per run; written by $PROG."
    echo "# Each run takes minutes; a run killed at the time limit is redone when the study"
    echo "# runs again. Override the limit with sbatch --time."
    echo "#SBATCH --job-name=curious-$1"
    echo "#SBATCH --array=1-$n"
    echo "#SBATCH --cpus-per-task=1"
    echo "#SBATCH --time=01:00:00"
    echo "#SBATCH --output=$OUT/logs/slurm-%A_%a.out"
    echo 'set -euo pipefail'
    echo ': "${SLURM_ARRAY_TASK_ID:?run this through sbatch --array, or set SLURM_ARRAY_TASK_ID}"'
    echo "# The manifest is embedded, not read from $OUT/manifest.txt, so that rewriting"
    echo "# that (a later invocation of the study) cannot shift the tasks of a queued array."
    echo "line=\$(sed -n \"\${SLURM_ARRAY_TASK_ID}p\" <<'MANIFEST'"
    printf '%s\n' "${MANIFEST_LINES[@]}"
    echo "MANIFEST"
    echo ")"
    echo '[[ -n $line ]] || { echo "no manifest line $SLURM_ARRAY_TASK_ID" >&2; exit 2; }'
    echo 'bash -c "$line"'
  } >"$file"
  echo "wrote $file ($n tasks). Submit it with:"
  echo "  sbatch $file"
  echo "and when every task is done, get the statistics and figures with this same command"
  echo "with --stats-only in place of --slurm."
}

# study_finish EXPERIMENT STATS_ARGS...: writes the manifest, then per MODE runs it, or
# writes the Slurm script, and finally the statistics (OUT/study.md, OUT/study.json) and
# the figures (OUT/figures/GROUP). Exits 1 when a run failed or is unfinished.
study_finish() {
  local experiment=$1 n=${#MANIFEST_LINES[@]} failed=0
  shift
  printf '%s\n' "${MANIFEST_LINES[@]}" >"$OUT/manifest.txt"
  case $MODE in
    manifest-only) echo "wrote $OUT/manifest.txt ($n runs)"; return 0 ;;
    slurm) write_sbatch "$experiment"; return 0 ;;
    run)
      command -v parallel >/dev/null ||
        { echo "$PROG: GNU parallel is missing (bash scripts/install-deps.sh)" >&2; exit 1; }
      echo "$PROG: $n runs, ${JOBS:-$(nproc)} at a time; manifest $OUT/manifest.txt" >&2
      parallel --will-cite --jobs "${JOBS:-$(nproc)}" --halt never \
        --joblog "$OUT/logs/joblog.txt" <"$OUT/manifest.txt" || failed=1 ;;
  esac

  local i dirs=() unfinished
  declare -A done_dirs=() group_dirs=()
  while IFS= read -r i; do done_dirs[$i]=1; done < <(
    bash "$STUDY_SCRIPTS/study_run.sh" --finished "${RUN_NAMES[@]/#/$OUT/}")
  for i in "${!RUN_NAMES[@]}"; do
    if [[ -n ${done_dirs[$OUT/${RUN_NAMES[i]}]:-} ]]; then
      dirs+=("$OUT/${RUN_NAMES[i]}")
      group_dirs[${RUN_GROUPS[i]}]+="$OUT/${RUN_NAMES[i]}"$'\n'
    fi
  done
  unfinished=$((n - ${#dirs[@]}))
  if ((unfinished)); then
    echo "$PROG: $unfinished of $n runs are not finished (logs in $OUT/logs); statistics over the rest" >&2
    failed=1
  fi
  ((${#dirs[@]})) || { echo "$PROG: no finished run" >&2; exit 1; }

  "$PY" "$STUDY_SCRIPTS/study_stats.py" "$experiment" "$@" --json "$OUT/study.json" \
    "${dirs[@]}" >"$OUT/study.md" || { echo "$PROG: study_stats.py failed" >&2; exit 1; }
  cat "$OUT/study.md"
  echo
  echo "statistics: $OUT/study.md, $OUT/study.json"

  # One report per group: comparison figures of runs with different tie rules,
  # schedules or imperfections would overlay incomparable curves.
  local group group_list
  mkdir -p "$OUT/figures"
  for group in $(printf '%s\n' "${!group_dirs[@]}" | sort); do
    mapfile -t group_list < <(printf '%s' "${group_dirs[$group]}")
    if "$CURIOUS" report "${group_list[@]}" --out "$OUT/figures/$group" \
        >"$OUT/logs/report-$group.log" 2>&1; then
      echo "figures: $OUT/figures/$group/"
    else
      echo "$PROG: curious report failed for $group (log $OUT/logs/report-$group.log)" >&2
      failed=1
    fi
  done
  return "$failed"
}
