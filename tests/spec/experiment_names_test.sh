#!/usr/bin/env bash
# `--experiment NAME` runs the shipped spec whose name: is NAME, any of them, the names
# being the specs' own; an unknown name is one line naming the known ones.
#   bash experiment_names_test.sh SOURCE_DIR PATH_TO_CURIOUS
set -u
SRC=${1:?usage: experiment_names_test.sh SOURCE_DIR PATH_TO_CURIOUS}
C=${2:?usage: experiment_names_test.sh SOURCE_DIR PATH_TO_CURIOUS}
TMP=$(mktemp -d "${TMPDIR:-/tmp}/experiment_names.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
failures=0
. "$(dirname "${BASH_SOURCE[0]}")/../lib/refusal.sh"

# runs NAME TRANSITIONS: a run of the shipped spec NAME, its spec.yaml naming it.
runs() {
  local name=$1 transitions=$2 out="$TMP/run-$1"
  if ! "$C" explore --experiment "$name" --transitions "$transitions" --seed 3 --no-progress \
      --out "$out" >"$TMP/out" 2>"$TMP/err"; then
    fail "--experiment $name: $(head -3 "$TMP/err")"; return
  fi
  local before=$failures file
  [ -n "$(ls "$out"/model*.json 2>/dev/null)" ] || fail "--experiment $name wrote no model"
  grep -qx "name: $name" "$out/spec.yaml" || fail "--experiment $name: spec.yaml names another"
  # One file of transitions per agent (transitions_AGENT.csv when there are several); a
  # parent agent's (transitions_parent.csv) begins only after its children's start_after.
  for file in "$out"/transitions*.csv; do
    [ "$(basename "$file")" = transitions_parent.csv ] && continue
    [ -f "$file" ] && [ "$(tail -n +2 "$file" | wc -l)" -ge "$transitions" ] ||
      fail "--experiment $name: fewer than $transitions transitions in $(basename "$file")"
  done
  [ "$failures" -eq "$before" ] && echo "ok: --experiment $name ($transitions transitions)"
}

# The two that no hard-coded list named, as the issue asks; the others briefly.
runs whole-arm 200
runs humanoid-arm 200
for file in "$SRC"/experiments/*.yaml; do
  name=$(sed -n 's/^name: *//p' "$file")
  case $name in whole-arm|humanoid-arm) ;; *) runs "$name" 3 ;; esac
done

# An unknown name: exit status 2, one line, every shipped name in it.
"$C" explore --experiment maze --out "$TMP/maze" >"$TMP/out" 2>"$TMP/err"
rc=$?
[ "$rc" -eq 2 ] || fail "unknown experiment: exit status $rc, not 2"
[ "$(wc -l <"$TMP/err")" -eq 1 ] || fail "unknown experiment: not one line: $(cat "$TMP/err")"
for file in "$SRC"/experiments/*.yaml; do
  name=$(sed -n 's/^name: *//p' "$file")
  grep -q -- "$name" "$TMP/err" || fail "unknown experiment: '$name' not among the known"
done
grep -q "'maze'" "$TMP/err" || fail "unknown experiment: the message does not name 'maze'"
[ -e "$TMP/maze" ] && fail "unknown experiment: wrote $TMP/maze"
echo "ok: $(cat "$TMP/err")"

# A spec added to the experiments folder is named like the shipped ones: the names are data.
mkdir -p "$TMP/experiments"
sed -e 's/^name: humanoid-arm/name: my-arm/' -e "s|^robot: mujoco-humanoid|robot: $SRC/robots/mujoco-humanoid|" \
  "$SRC/experiments/mujoco-humanoid-arm.yaml" >"$TMP/experiments/my.yaml"
if CURIOUS_EXPERIMENTS="$TMP/experiments" "$C" explore --experiment my-arm --transitions 3 \
    --no-progress --out "$TMP/my" >/dev/null 2>"$TMP/err"; then
  grep -qx "name: my-arm" "$TMP/my/spec.yaml" || fail "my-arm: spec.yaml names another"
  echo "ok: --experiment my-arm from \$CURIOUS_EXPERIMENTS"
else
  fail "--experiment my-arm: $(cat "$TMP/err")"
fi
CURIOUS_EXPERIMENTS="$TMP/experiments" "$C" explore --experiment single-arm --out "$TMP/x" \
  >/dev/null 2>"$TMP/err" && fail "single-arm found outside \$CURIOUS_EXPERIMENTS"
grep -q "my-arm" "$TMP/err" || fail "the known names are not the folder's: $(cat "$TMP/err")"

[ "$failures" -eq 0 ] || { echo "$failures failure(s)"; exit 1; }
echo "all experiment-name checks passed"
