#!/usr/bin/env bash
# The kill test at benchmark size (issue 11): a 4000-transition single-arm run and a table
# run of 1000 transitions per agent (3000 in all), each killed with SIGKILL at 20 random
# moments and resumed each time with `explore --resume DIR`; prints, per experiment, the
# kills, the committed transitions lost (must be 0) and whether every transitions*.csv,
# rewards*.csv and model*.json (and every transitions and trajectory row) equals the
# uninterrupted run's with the same seed. TRANSITIONS replaces the single-arm run's 4000
# (the table's is a quarter of it): the test's are tiny.
#   bash scripts/kill_bench.sh [PATH_TO_CURIOUS] [KILLS] [TRANSITIONS]   (KILL_SEED=N: another draw)
set -u
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CURIOUS=${1:-$ROOT/build/curious}
KILLS=${2:-20}
N=${3:-4000}
SEED=${KILL_SEED:-4000}
[ -x "$CURIOUS" ] || { echo "kill_bench: '$CURIOUS' is not an executable" >&2; exit 2; }
if ! [[ $KILLS =~ ^[1-9][0-9]*$ && $N =~ ^[1-9][0-9]*$ ]] || ((N < 4)); then
  echo "kill_bench: KILLS '$KILLS' must be >= 1 and TRANSITIONS '$N' >= 4" >&2
  exit 2
fi
TMP=$(mktemp -d "${TMPDIR:-/tmp}/kill_bench.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
cp "$CURIOUS" "$TMP/curious"  # one binary throughout, whatever is rebuilt meanwhile
echo "kill_bench: $KILLS kills each, kill-time seed $SEED, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
status=0
start=$(date +%s)
/usr/bin/python3 "$ROOT/tests/experiments/kill_resume.py" "$TMP/curious" "$TMP" \
  --kills "$KILLS" --seed "$SEED" --label "single-arm-$N" -- --transitions "$N" --seed 1 || status=1
/usr/bin/python3 "$ROOT/tests/experiments/kill_resume.py" "$TMP/curious" "$TMP" \
  --kills "$KILLS" --seed "$((SEED + 1))" --label "table-$((N / 4))" -- --experiment table --transitions "$((N / 4))" --seed 1 || status=1
echo "kill_bench: $(($(date +%s) - start)) s in all; $([ $status -eq 0 ] && echo ok || echo FAILED)"
exit $status
