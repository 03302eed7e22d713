#!/usr/bin/env bash
# Specs end to end: `--spec FILE` and the `--experiment` shorthand give the same model
# file, metadata included; the filled spec a run stores runs again to the same model; and
# MuJoCo's humanoid runs on either arm from specs that differ only in right_/left_.
#   bash spec_run_test.sh SOURCE_DIR PATH_TO_CURIOUS
set -u
SOURCE=${1:?usage: spec_run_test.sh SOURCE_DIR PATH_TO_CURIOUS}
CURIOUS=${2:?usage: spec_run_test.sh SOURCE_DIR PATH_TO_CURIOUS}
TMP=$(mktemp -d "${TMPDIR:-/tmp}/spec_run_test.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
failures=0
. "$(dirname "${BASH_SOURCE[0]}")/../lib/refusal.sh"
explore() { "$CURIOUS" explore --no-progress "$@" >/dev/null 2>"$TMP/err" || { fail "explore $*: $(cat "$TMP/err")"; return 1; }; }

for experiment in single-arm table; do
  spec="$SOURCE/experiments/icub-$experiment.yaml"
  explore --experiment "$experiment" --transitions 4 --seed 2 --out "$TMP/$experiment-short"
  explore --spec "$spec" --transitions 4 --seed 2 --out "$TMP/$experiment-spec"
  # The filled spec of the first run, run again as it is.
  explore --spec "$TMP/$experiment-short/spec.yaml" --out "$TMP/$experiment-again"
  for model in "$TMP/$experiment-short"/model*.json; do
    name=$(basename "$model")
    cmp -s "$model" "$TMP/$experiment-spec/$name" || fail "$experiment: --spec and --experiment differ in $name"
    cmp -s "$model" "$TMP/$experiment-again/$name" || fail "$experiment: the stored spec.yaml gives another $name"
  done
  cmp -s "$TMP/$experiment-short/spec.yaml" "$TMP/$experiment-again/spec.yaml" ||
    fail "$experiment: the stored spec.yaml does not fill in to itself"
  echo "ok: $experiment: --spec, --experiment and the stored spec.yaml give the same models"
done

humanoid="$SOURCE/experiments/mujoco-humanoid-arm.yaml"
sed 's/right_/left_/g' "$humanoid" >"$TMP/humanoid-left.yaml"
for side in right left; do
  spec=$humanoid
  [ "$side" = left ] && spec="$TMP/humanoid-left.yaml"
  if explore --spec "$spec" --transitions 12 --out "$TMP/humanoid-$side"; then
    /usr/bin/python3 - "$TMP/humanoid-$side/summary.json" "$side" <<'PY' || fail "humanoid $side arm: summary"
import json, sys
summary = json.load(open(sys.argv[1]))
side = sys.argv[2]
assert summary["transitions"] == 12, summary["transitions"]
assert summary["states_total"] == 27 and summary["state_actions_total"] == 216
assert summary["joints"] == [f"{side}_shoulder1", f"{side}_shoulder2", f"{side}_elbow"], summary["joints"]
PY
    echo "ok: the humanoid's $side arm explores from a spec"
  fi
done

if [ "$failures" -ne 0 ]; then
  echo "$failures failed"; exit 1
fi
echo "all spec runs passed"
