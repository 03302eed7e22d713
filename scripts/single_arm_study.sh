#!/usr/bin/env bash
# The paper's comparison of explorers on the single arm (section 3.1, Figures 4-5):
# curious for 4000 transitions, least-tried and random until every state-action has been
# tried (at most 20 000), each over seeds 1-5, two runs at a time; then the comparison
# figures and a table of first full coverage.
#   bash scripts/single_arm_study.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
BUILD=${1:-build}
OUT=${2:-runs/single-arm-study}
SEEDS=${SEEDS:-"1 2 3 4 5"}
mkdir -p "$OUT"

jobs=()
for seed in $SEEDS; do
  jobs+=("curious $seed 4000")
  jobs+=("least-tried $seed 20000 --until-covered")
  jobs+=("random $seed 20000 --until-covered")
done
printf '%s\n' "${jobs[@]}" | xargs -P 2 -L 1 bash -c '
  explorer=$0 seed=$1 n=$2 extra=${3:-}
  dir='"$OUT"'/$explorer-seed$seed
  '"$BUILD"'/curious explore --experiment single-arm --explorer $explorer --seed $seed \
    --transitions $n $extra --out $dir --overwrite --no-progress >/dev/null || exit 255
  echo "done $dir"'

"$BUILD/curious" report "$OUT"/*-seed* --out "$OUT/figures" >/dev/null
/usr/bin/python3 - "$OUT" <<'PY'
import json, pathlib, statistics, sys
out = pathlib.Path(sys.argv[1])
rows = {}
for summary in sorted(out.glob("*-seed*/summary.json")):
    s = json.loads(summary.read_text())
    rows.setdefault(s["explorer"], []).append(s)
print("| explorer | seeds | first full coverage (per seed) | median | wall s per 1000 transitions |")
print("|---|---|---|---|---|")
for explorer, runs in rows.items():
    firsts = [r["first_full_coverage"] for r in runs]
    known = [f for f in firsts if f is not None]
    median = statistics.median(known) if len(known) == len(firsts) else None
    speed = statistics.median(1000 * r["wall_seconds"] / r["transitions"] for r in runs)
    cells = ", ".join(str(f) if f is not None else ">%d" % r["transitions"] for f, r in zip(firsts, runs))
    print(f"| {explorer} | {len(runs)} | {cells} | {median} | {speed:.1f} |")
PY
