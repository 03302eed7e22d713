#!/usr/bin/env bash
# The paper's table experiment (section 3.2, Figures 8-10): three agents (torso and both
# arms) at the work table for 18 000 transitions, curious against random, over seeds 1-3,
# two runs at a time; then the comparison figures and a table of near-table shares.
#   bash scripts/table_study.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
BUILD=${1:-build}
OUT=${2:-runs/table-study}
SEEDS=${SEEDS:-"1 2 3"}
TRANSITIONS=${TRANSITIONS:-18000}
mkdir -p "$OUT"

for seed in $SEEDS; do
  for explorer in curious random; do echo "$explorer $seed"; done
done | xargs -P 2 -L 1 bash -c '
  dir='"$OUT"'/$0-seed$1
  '"$BUILD"'/curious explore --experiment table --explorer $0 --seed $1 \
    --transitions '"$TRANSITIONS"' --out $dir --overwrite --no-progress >/dev/null || exit 255
  echo "done $dir"'

"$BUILD/curious" report "$OUT"/*-seed* --out "$OUT/figures" >/dev/null
/usr/bin/python3 - "$OUT" <<'PY'
import json, pathlib, statistics, sys
out = pathlib.Path(sys.argv[1])
print("| explorer | seed | wall s | robot s | left arm near table | right arm near table |")
print("|---|---|---|---|---|---|")
shares = {}
for summary in sorted(out.glob("*-seed*/summary.json")):
    s = json.loads(summary.read_text())
    cells = []
    for arm in ("left_arm", "right_arm"):
        a = s["agents"][arm]
        share = a["near_table"] / a["transitions"]
        shares.setdefault(s["explorer"], []).append(share)
        cells.append(f'{a["near_table"]}/{a["transitions"]} ({100 * share:.1f} %)')
    print(f'| {s["explorer"]} | {s["seed"]} | {s["wall_seconds"]:.0f} | {s["robot_seconds"]:.0f} | {cells[0]} | {cells[1]} |')
for explorer, values in shares.items():
    print(f"median near-table share, {explorer}: {100 * statistics.median(values):.1f} %")
PY
