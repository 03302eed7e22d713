#!/usr/bin/env bash
# What recording the trajectory costs (issue 17, docs/results.md "Watching it learn"): a
# 4000-transition single-arm run with the trajectory at its default 10 Hz and the same run
# with it at 0.01 Hz (one sample per 100 s of robot time: about none), one build,
# alternately, PAIRS pairs. Prints wall, user and system seconds of each, the loop's own
# wall time (summary.json), and the trajectory's rows and the database's size. OUT is
# emptied first. TRANSITIONS shortens the runs (the test's).
#   bash scripts/trajectory_overhead.sh [CURIOUS] [OUT] [PAIRS] [TRANSITIONS]
set -u
C=${1:-build/curious}
D=${2:-/tmp/trajectory_overhead}
PAIRS=${3:-3}
N=${4:-4000}
[ -x "$C" ] || { echo "trajectory_overhead: '$C' is not an executable" >&2; exit 2; }
[[ $PAIRS =~ ^[1-9][0-9]*$ && $N =~ ^[1-9][0-9]*$ ]] ||
  { echo "trajectory_overhead: PAIRS '$PAIRS' and TRANSITIONS '$N' must be whole numbers >= 1" >&2; exit 2; }
rm -rf "$D"
mkdir -p "$D"
for pair in $(seq "$PAIRS"); do
  for hz in 10 0.01; do
    out="$D/hz$hz-$pair"
    /usr/bin/time -f "%e %U %S" "$C" explore --experiment single-arm --transitions "$N" --seed 1 \
      --no-progress --set trajectory_hz=$hz --out "$out" >/dev/null 2>"$out.time"
    loop=$(/usr/bin/python3 -c "import json,sys; print(round(json.load(open(sys.argv[1]))['wall_seconds'], 2))" "$out/summary.json")
    rows=$(/usr/bin/python3 -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute('SELECT count(*) FROM trajectory').fetchone()[0])" "$out/run.sqlite")
    size=$(du -k "$out/run.sqlite" | cut -f1)
    echo "pair $pair trajectory_hz=$hz: $(tail -1 "$out.time") (wall user sys s), loop $loop s, $rows samples, run.sqlite $size KB"
  done
done
