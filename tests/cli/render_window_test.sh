#!/usr/bin/env bash
# `curious render` over a window of robot time (issue 30, Figure 8): --from/--to for
# pictures, --every, --heights and --no-stand; every bad window or spacing refused in one
# line with nothing written.
#   bash render_window_test.sh PATH_TO_CURIOUS
set -u
C=${1:?usage: render_window_test.sh PATH_TO_CURIOUS}
PY=/usr/bin/python3
TMP=$(mktemp -d "${TMPDIR:-/tmp}/render_window_test.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
failures=0
. "$(dirname "${BASH_SOURCE[0]}")/../lib/refusal.sh"

# A few transitions at the table: a run of some tens of seconds of robot time.
"$C" explore --experiment table --transitions 3 --seed 1 --no-progress --out "$TMP/run" \
  >/dev/null 2>"$TMP/err" || { echo "FAIL: the run: $(cat "$TMP/err")"; exit 1; }

# refused ARGS... WHAT: exit non-zero, one line on stderr that says WHAT, no figures.
refused() {
  local what=$1
  shift
  rm -rf "$TMP/figs"
  if "$C" "$@" >"$TMP/out" 2>"$TMP/err"; then
    fail "'$*' succeeded"
  elif [ "$(wc -l <"$TMP/err")" -ne 1 ]; then
    fail "'$*' printed $(wc -l <"$TMP/err") lines: $(cat "$TMP/err")"
  elif ! grep -q -- "$what" "$TMP/err"; then
    fail "'$*': the error does not say '$what': $(cat "$TMP/err")"
  elif [ -e "$TMP/figs" ]; then
    fail "'$*' wrote figures"
  else
    echo "ok: $(cat "$TMP/err")"
  fi
}
R=(render "$TMP/run" --out "$TMP/figs" --views front --width 64 --height 48)
refused "--every must be a positive" "${R[@]}" --every 0
refused "--every must be a positive" "${R[@]}" --every -30
refused "--from -1 s is outside the run's trajectory" "${R[@]}" --from -1
refused "--to must be after --from" "${R[@]}" --from 5 --to 5
refused "--to must be after --from" "${R[@]}" --from 8 --to 3
refused "beyond its end" "${R[@]}" --from 1e6
refused "beyond its end" "${R[@]}" --heights --from 1e6
refused "at most 5000" "${R[@]}" --every 0.0001
refused "excludes" "${R[@]}" --every 30 --poses 10
refused "excludes" render "$TMP/run" --video "$TMP/figs/v.mp4" --every 30
refused "excludes" render "$TMP/run" --video "$TMP/figs/v.mp4" --heights
refused "beyond its end" render "$TMP/run" --video "$TMP/figs/v.mp4" --from 1e6
refused "--every: 'often' is not a number" "${R[@]}" --every often

# The first hour, one pose every 2 s: the run is shorter, so the window is cut at its end.
if "$C" render "$TMP/run" --heights --from 0 --to 3600 --every 2 >"$TMP/heights.json" 2>"$TMP/err"; then
  $PY - "$TMP/heights.json" <<'PY' || fail "render --heights: $(cat "$TMP/heights.json")"
import json, math, sys
h = json.load(open(sys.argv[1]))
w = h["window"]
assert w["cut_at_end"] and w["to_s"] < 3600, w
assert h["every_s"] == 2
assert len(h["poses"]) == math.floor((w["to_s"] - w["from_s"]) / 2) + 1, len(h["poses"])
assert h["parts"] == ["left_arm", "right_arm"] or sorted(h["parts"]) == ["left_arm", "right_arm"], h["parts"]
assert h["table_geom"] == "table_top"
# The arms start raised forward, clear of the table.
assert all(0 < p["height_m"][a] < 1 for p in h["poses"] for a in h["parts"]), h["poses"][0]
print("ok: --heights:", len(h["poses"]), "poses over", w)
PY
else
  fail "render --heights: $(cat "$TMP/err")"
fi

# A composite over a window inside the run: its sidecar says the window and the spacing.
if "$C" "${R[@]}" --from 1 --to 8 --every 3 >"$TMP/out" 2>"$TMP/err"; then
  $PY - "$TMP/figs/composite.json" <<'PY' || fail "the sidecar: $(cat "$TMP/figs/composite.json")"
import json, sys
c = json.load(open(sys.argv[1]))["composite"]
assert c["window"]["from_s"] == 1 and c["window"]["to_s"] == 8, c["window"]
assert not c["window"]["cut_at_end"], c["window"]
assert c["every_s"] == 3 and c["poses"] == 3 and c["max_poses"] is None, c
assert all(abs(t - want) < 0.06 for t, want in zip(c["pose_robot_s"], (1, 4, 7))), c["pose_robot_s"]
assert c["stand"]["drawn"] and c["stand"]["pedestals"] == 1 and c["stand"]["legged_tops"] == 1, c["stand"]
assert len(c["hand_heights"]["poses"]) == 3
print("ok: the sidecar:", c["window"], c["every_s"], c["stand"])
PY
  [ -s "$TMP/figs/composite_front.png" ] || fail "no composite_front.png"
else
  fail "render --from 1 --to 8 --every 3: $(cat "$TMP/err")"
fi
# --camera-from: another render's cameras, so that two runs are seen from the same viewpoint.
cp "$TMP/figs/composite.json" "$TMP/cameras.json"
if "$C" render "$TMP/run" --out "$TMP/figs2" --views front --width 64 --height 48 --poses 2 \
  --camera-from "$TMP/cameras.json" >"$TMP/out" 2>"$TMP/err"; then
  $PY -c "import json,sys; a,b=(json.load(open(f))['composite']['cameras'] for f in sys.argv[1:]); assert a == b, (a, b)" \
    "$TMP/cameras.json" "$TMP/figs2/composite.json" || fail "--camera-from did not keep the cameras"
else
  fail "render --camera-from: $(cat "$TMP/err")"
fi
refused "no such file" "${R[@]}" --camera-from "$TMP/none.json"
refused "has no camera for view 'top'" render "$TMP/run" --out "$TMP/figs" --views top \
  --camera-from "$TMP/cameras.json"
echo '{"composite": {}}' >"$TMP/bad.json"
refused "missing field 'cameras'" "${R[@]}" --camera-from "$TMP/bad.json"

# --no-stand: the old look, recorded.
rm -rf "$TMP/figs"
if "$C" "${R[@]}" --poses 3 --no-stand >"$TMP/out" 2>"$TMP/err"; then
  $PY -c "import json,sys; c=json.load(open(sys.argv[1]))['composite']; assert not c['stand']['drawn'] and c['max_poses'] == 3 and c['every_s'] is None, c" \
    "$TMP/figs/composite.json" || fail "--no-stand's sidecar"
else
  fail "render --no-stand: $(cat "$TMP/err")"
fi

if [ "$failures" -ne 0 ]; then
  echo "render_window_test: $failures failure(s)"
  exit 1
fi
echo "render_window_test: ok"
