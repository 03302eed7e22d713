#!/usr/bin/env bash
# The kill test at benchmark size (issue 11): a 4000-transition single-arm run and a table
# run of 1000 transitions per agent (3000 in all), each killed with SIGKILL at 20 random
# moments and resumed each time with `explore --resume DIR`; prints, per experiment, the
# kills, the committed transitions lost (must be 0) and whether every transitions*.csv,
# rewards*.csv and model*.json (and every transitions and trajectory row) equals the
# uninterrupted run's with the same seed.
#   bash scripts/kill_bench.sh [PATH_TO_CURIOUS] [KILLS]      (KILL_SEED=N: another draw)
set -u
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CURIOUS=${1:-$ROOT/build/curious}
KILLS=${2:-20}
SEED=${KILL_SEED:-4000}
TMP=$(mktemp -d "${TMPDIR:-/tmp}/kill_bench.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
cp "$CURIOUS" "$TMP/curious"  # one binary throughout, whatever is rebuilt meanwhile
echo "kill_bench: $KILLS kills each, kill-time seed $SEED, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
status=0
start=$(date +%s)
/usr/bin/python3 "$ROOT/tests/experiments/kill_resume.py" "$TMP/curious" "$TMP" \
  --kills "$KILLS" --seed "$SEED" --label single-arm-4000 -- --transitions 4000 --seed 1 || status=1
/usr/bin/python3 "$ROOT/tests/experiments/kill_resume.py" "$TMP/curious" "$TMP" \
  --kills "$KILLS" --seed "$((SEED + 1))" --label table-1000 -- --experiment table --transitions 1000 --seed 1 || status=1
echo "kill_bench: $(($(date +%s) - start)) s in all; $([ $status -eq 0 ] && echo ok || echo FAILED)"
exit $status
