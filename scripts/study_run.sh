#!/usr/bin/env bash
# One line of a study's manifest (scripts/study_lib.sh writes them): runs COMMAND, a
# `curious explore ... --out RUN_DIR --overwrite`, unless RUN_DIR already holds a finished
# run, so that a manifest can be run again or extended with more seeds without redoing work.
#   bash scripts/study_run.sh RUN_DIR -- COMMAND...
#   bash scripts/study_run.sh --finished RUN_DIR...   prints the finished ones; exit 0 if all are
# Finished means RUN_DIR/summary.json parses and says "interrupted": false. Anything else
# (no summary, a run stopped by Ctrl-C or by a Slurm time limit, a half-written file) is
# run again from scratch, which is why COMMAND carries --overwrite.
# COMMAND's output goes to RUN_DIR/../logs/NAME.log, outside the run directory because
# --overwrite clears that.
set -euo pipefail
PY=/usr/bin/python3  # Debian's interpreter; json is all this needs

# finished DIR...: prints the DIRs that hold a finished run; exit 0 when all do.
finished() {
  "$PY" -S - "$@" 2>/dev/null <<'EOF'
import json, os, sys
missing = 0
for d in sys.argv[1:]:
    try:
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
    except (OSError, ValueError):
        s = None
    if isinstance(s, dict) and s.get("interrupted") is False:
        print(d)
    else:
        missing += 1
sys.exit(1 if missing else 0)
EOF
}

if [[ ${1:-} == --finished ]]; then
  [[ $# -ge 2 ]] || { echo "study_run: usage: study_run.sh --finished RUN_DIR..." >&2; exit 2; }
  shift
  finished "$@"
  exit
fi
if [[ $# -lt 3 || $2 != -- ]]; then
  echo "study_run: usage: study_run.sh RUN_DIR -- COMMAND..." >&2
  exit 2
fi
dir=${1%/}
shift 2
name=$(basename "$dir")

if finished "$dir" >/dev/null; then
  echo "skip $name (finished)"
  exit 0
fi
logs="$(dirname "$dir")/logs"
mkdir -p "$logs"
log="$logs/$name.log"
start=$SECONDS
if "$@" >"$log" 2>&1 && finished "$dir" >/dev/null; then
  echo "done $name in $((SECONDS - start)) s"
else
  rc=$?
  echo "FAIL $name (exit $rc, log $log)" >&2
  exit 1
fi
