#!/usr/bin/env bash
# A real Slurm cluster in the tests (issue 26, item 5). Starts a one-node cluster of its own
# (slurm_cluster.sh) and always stops it again, also on failure or interruption. Then:
# 1. the cluster itself: an `sbatch --array=1-3 --wait` of a script writing one file per
#    task leaves all three files;
# 2. the study runner, when `curious study --help` offers --slurm: a three-run study run with
#    `--slurm --wait` (three array tasks) and with the local runner gives byte-identical
#    model*.json and transitions*.csv for every run. Without the runner, it says
#    "skipped: no study runner" and only the first half asserts.
#   bash slurm_test.sh PATH_TO_CURIOUS SOURCE_DIR
set -u
C=${1:?usage: slurm_test.sh PATH_TO_CURIOUS SOURCE_DIR}
SRC=${2:?usage: slurm_test.sh PATH_TO_CURIOUS SOURCE_DIR}
CLUSTER="$SRC/tests/study/slurm_cluster.sh"
[ -f "$CLUSTER" ] || {
  echo "FAIL: $SRC is not the source directory (no tests/study/slurm_cluster.sh)"
  exit 1
}
TMP=$(mktemp -d "${TMPDIR:-/tmp}/slurm_test.XXXXXX")
# Time limits of the waits below, in seconds: a stuck job fails the test, it never hangs.
# With the cluster's own (start 40 s, stop 20 s) they stay under ctest's TIMEOUT, so that
# the trap, not ctest's kill, stops the daemons.
job_limit=45
study_limit=90

cleanup() {
  bash "$CLUSTER" stop "$TMP/cluster"
  rm -rf "$TMP"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
failures=0
. "$(dirname "${BASH_SOURCE[0]}")/../lib/refusal.sh"

bash "$CLUSTER" start "$TMP/cluster" || {
  echo "FAIL: the test cluster did not start"
  exit 1
}
export SLURM_CONF="$TMP/cluster/slurm.conf"
echo "ok: cluster up: $(sinfo -h -N -o '%N %t %c CPUs')"

# --- the cluster itself ---------------------------------------------------------------------
mkdir -p "$TMP/array/out"
cat >"$TMP/array/task.sh" <<'EOF'
#!/usr/bin/env bash
echo "task $SLURM_ARRAY_TASK_ID of job $SLURM_ARRAY_JOB_ID" >"$ARRAY_OUT/task_$SLURM_ARRAY_TASK_ID"
EOF
# The array tasks of every job this cluster ran, one "JOB TASK STATE" a line: finished jobs
# stay listed for slurmctld's MinJobAge (300 s), longer than this test.
array_tasks() {
  timeout 5 squeue -h -t all -o '%F %K %T' | sort
}

if ! (cd "$TMP/array" && ARRAY_OUT="$TMP/array/out" timeout "$job_limit" \
  sbatch --parsable --wait --array=1-3 --output="$TMP/array/log_%A_%a.out" task.sh \
  >"$TMP/array/sbatch.out" 2>"$TMP/array/sbatch.err"); then
  fail "sbatch --array=1-3 --wait did not finish in ${job_limit}s or failed: $(tail -n 2 "$TMP/array/sbatch.err" | tr '\n' ' ')"
else
  for i in 1 2 3; do
    if ! grep -q "^task $i of job " "$TMP/array/out/task_$i" 2>/dev/null; then
      fail "array task $i left no file: $(cat "$TMP/array"/log_*_"$i".out 2>/dev/null)"
    fi
  done
  [ "$failures" -eq 0 ] && echo "ok: sbatch --array=1-3 --wait: three tasks, three files"
fi
array_tasks >"$TMP/tasks.before"

# --- the study runner under Slurm and on this machine ---------------------------------------
# The model and transition files of the runs under one study directory, by relative path.
run_files() {
  (cd "$1" && find . \( -name 'model*.json' -o -name 'transitions*.csv' \) -not -path './logs/*' |
    sort)
}

# Each file in both lists and byte-identical; at least one transitions file per run.
compare_runs() {
  local slurm=$1 local=$2 f count before=$failures
  run_files "$slurm" >"$TMP/slurm.files"
  run_files "$local" >"$TMP/local.files"
  if ! cmp -s "$TMP/slurm.files" "$TMP/local.files"; then
    fail "the runs' files differ between --slurm and local: $(diff "$TMP/slurm.files" "$TMP/local.files" | grep '^[<>]' | head -n 4 | tr '\n' ' ')"
    return
  fi
  count=$(grep -c '/transitions[^/]*\.csv$' "$TMP/slurm.files")
  if [ "$count" -lt 3 ]; then
    fail "expected the transitions of 3 runs, found $count: $(tr '\n' ' ' <"$TMP/slurm.files")"
    return
  fi
  while read -r f; do
    cmp -s "$slurm/$f" "$local/$f" || fail "$f differs between --slurm and the local runner"
  done <"$TMP/slurm.files"
  [ "$failures" -eq "$before" ] || return
  echo "ok: $(wc -l <"$TMP/slurm.files") model and transition files byte-identical, --slurm and local"
}

if ! "$C" study --help 2>/dev/null | grep -q -- '--slurm'; then
  echo "skipped: no study runner ('$C study --help' offers no --slurm)"
else
  study="$TMP/study.yaml"
  cat >"$study" <<'EOF'
name: slurm-test
experiment: single-arm
seeds: [1, 2, 3]
axes:
  explorer: [curious]
set:
  transitions: 20
EOF
  # The jobs run where sbatch was called; PATH and SLURM_CONF go with them (--export=ALL).
  if ! (cd "$TMP" && timeout "$study_limit" "$C" study "$study" --out "$TMP/under-slurm" \
    --slurm --wait >"$TMP/slurm.out" 2>"$TMP/slurm.err"); then
    fail "curious study --slurm --wait failed: $(tail -n 3 "$TMP/slurm.err" | tr '\n' ' ')" \
      "$(tail -n 3 "$TMP"/under-slurm/logs/* 2>/dev/null | tr '\n' ' ')"
  elif [ ! -s "$TMP/under-slurm/study.sbatch" ]; then
    fail "curious study --slurm wrote no $TMP/under-slurm/study.sbatch"
  elif [ "$(grep -c . "$TMP/under-slurm/manifest.txt" 2>/dev/null)" != 3 ]; then
    fail "the manifest under Slurm does not hold 3 runs: $(cat "$TMP/under-slurm/manifest.txt" 2>/dev/null)"
  elif ! (cd "$TMP" && timeout "$study_limit" "$C" study "$study" --out "$TMP/local" \
    >"$TMP/local.out" 2>"$TMP/local.err"); then
    fail "curious study (local) failed: $(tail -n 3 "$TMP/local.err" | tr '\n' ' ')"
  else
    # The runs came from the cluster: one array job of three tasks, all completed.
    array_tasks | comm -13 "$TMP/tasks.before" - >"$TMP/tasks.study"
    if [ "$(cut -d' ' -f1 "$TMP/tasks.study" | sort -u | wc -l)" -ne 1 ] ||
      [ "$(grep -c ' COMPLETED$' "$TMP/tasks.study")" -ne 3 ] ||
      [ "$(wc -l <"$TMP/tasks.study")" -ne 3 ]; then
      fail "--slurm did not run one array job of 3 completed tasks: $(tr '\n' ';' <"$TMP/tasks.study")"
    else
      echo "ok: the study ran as one array job of 3 tasks, and with the local runner"
    fi
    compare_runs "$TMP/under-slurm" "$TMP/local"
  fi
fi

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "all passed"
