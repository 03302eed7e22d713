#!/usr/bin/env bash
# The reactive layer's soak: `curious check-safety` with hostile attractors (uniform over
# each joint's range widened by half of it on both sides, single parts and several at
# once) in both iCub scenes, over several seeds, then one table of settled, blocked,
# timeouts, violations and the deepest penetration, with the wall time. A benchmark, not
# a test (it takes tens of minutes): docs/results.md keeps its table.
#   bash scripts/safety_soak.sh [--per-scene N] [--seeds "LIST"] [--jobs J] BUILD_DIR OUT_DIR
# Defaults: 50 000 attractors per scene, split evenly over seeds 11-15 (rounded up per
# seed), 2 jobs at a time. The seeds are not those the field's parameters were chosen on
# (1, 2) or checked on (7): docs/design-notes.md, "Contact".
# Writes OUT_DIR/SCENE-seedS.json (check-safety's output), OUT_DIR/soak.md and soak.json.
# Exit: 0, 1 when a check failed or found a violation, 2 on bad arguments.
set -euo pipefail
per_scene=50000
seeds="11 12 13 14 15"
jobs=2
positional=()
usage() { echo "safety_soak: $1 (usage: bash scripts/safety_soak.sh [--per-scene N] [--seeds LIST] [--jobs J] BUILD_DIR OUT_DIR)" >&2; exit 2; }
while (($#)); do
  case $1 in
    --per-scene) [[ $# -ge 2 && $2 =~ ^[1-9][0-9]*$ ]] || usage "--per-scene needs a whole number >= 1"; per_scene=$2; shift 2 ;;
    --seeds) [[ $# -ge 2 && $2 =~ ^[0-9\ ]+$ && -n ${2// /} ]] || usage "--seeds needs a list of whole numbers"; seeds=$2; shift 2 ;;
    --jobs) [[ $# -ge 2 && $2 =~ ^[1-9][0-9]*$ ]] || usage "--jobs needs a whole number >= 1"; jobs=$2; shift 2 ;;
    -h | --help) sed -n '2,10p' "$0"; exit 0 ;;
    -*) usage "unknown option $1" ;;
    *) positional+=("$1"); shift ;;
  esac
done
[[ ${#positional[@]} -eq 2 ]] || usage "needs BUILD_DIR and OUT_DIR"
build=${positional[0]} out=${positional[1]}
[[ -x $build/curious ]] || usage "$build/curious: no such executable (build first)"
mkdir -p "$out" || usage "$out: cannot create it"
read -r -a seed_list <<<"$seeds"
per_run=$(( (per_scene + ${#seed_list[@]} - 1) / ${#seed_list[@]} ))

manifest="$out/manifest.txt"
: >"$manifest"
for scene in alone table; do
  for seed in "${seed_list[@]}"; do
    printf '%q check-safety --scene %q --seed %q --attractors %q > %q\n' \
      "$build/curious" "$scene" "$seed" "$per_run" "$out/$scene-seed$seed.json" >>"$manifest"
  done
done
start=$(date +%s)
status=0
parallel --jobs "$jobs" --halt never < "$manifest" || status=1
wall=$(( $(date +%s) - start ))

/usr/bin/python3 - "$out" "$wall" "$jobs" "${seed_list[@]}" <<'PY' || status=1
import json, pathlib, sys
out, wall, jobs = pathlib.Path(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
seeds = sys.argv[4:]
rows = []
for scene in ("alone", "table"):
    results = []
    for seed in seeds:  # the files this soak's manifest wrote, no others
        path = out / f"{scene}-seed{seed}.json"
        try:
            results.append(json.loads(path.read_text()))
        except (OSError, ValueError) as error:
            sys.exit(f"safety_soak: {path}: no check-safety result ({error.__class__.__name__})")
    row = {"scene": scene, "checks": len(results)}
    for key in ("attractors", "settled", "blocked", "timeouts", "joint_limit_violations",
                "constraint_violations", "wall_seconds"):
        row[key] = sum(r[key] for r in results)
    deepest = max(results, key=lambda r: r["max_penetration_mm"])
    row["max_penetration_mm"] = deepest["max_penetration_mm"]
    row["penetration_pair"] = deepest["worst"]["penetration_pair"]
    rows.append(row)
summary = {"rows": rows, "wall_seconds": wall, "jobs": jobs}
(out / "soak.json").write_text(json.dumps(summary, indent=1) + "\n")
lines = ["| scene | attractors | settled | blocked | timeouts | joint-limit violations | "
         "constraint violations | deepest penetration | summed wall time of its checks |",
         "|---|---|---|---|---|---|---|---|---|"]
for r in rows:
    pair = f" ({r['penetration_pair']})" if r["penetration_pair"] else ""
    lines.append(f"| {r['scene']} | {r['attractors']} | {r['settled']} | {r['blocked']} | "
                 f"{r['timeouts']} ({100 * r['timeouts'] / r['attractors']:.2f} %) | "
                 f"{r['joint_limit_violations']} | {r['constraint_violations']} | "
                 f"{r['max_penetration_mm']:.2f} mm{pair} | {r['wall_seconds'] / 60:.1f} min |")
lines.append("")
lines.append(f"Wall time {wall / 60:.1f} min, {jobs} checks at a time.")
(out / "soak.md").write_text("\n".join(lines) + "\n")
print("\n".join(lines))
violations = sum(r["joint_limit_violations"] + r["constraint_violations"] for r in rows)
sys.exit(1 if violations else 0)
PY
exit $status
