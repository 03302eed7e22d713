#!/usr/bin/env bash
# The live viewer (issue 17). Under Xvfb, `curious demo --view` opens a window that shows
# the robot: a screenshot of the display is taken while the demo moves and checked for
# the robot's pixels (SHOT=FILE keeps it, to look at). Without a display, `--view` fails at
# once with one line that says so, and nothing runs: no run directory, no output.
#   bash view_test.sh PATH_TO_CURIOUS
set -u
C=${1:?usage: view_test.sh PATH_TO_CURIOUS}
PY=/usr/bin/python3
TMP=$(mktemp -d "${TMPDIR:-/tmp}/view_test.XXXXXX")
xvfb_pid=
demo_pid=
cleanup() {
  [ -n "$demo_pid" ] && kill "$demo_pid" 2>/dev/null
  [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null
  rm -rf "$TMP"
}
trap cleanup EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# --- no display ---------------------------------------------------------------------------
for command in "demo --view" \
  "explore --experiment single-arm --transitions 5 --no-progress --view --out $TMP/run"; do
  # shellcheck disable=SC2086
  env -u DISPLAY -u WAYLAND_DISPLAY "$C" $command >"$TMP/out" 2>"$TMP/err"
  code=$?
  if [ "$code" -eq 0 ]; then
    fail "'$command' without a display succeeded"
  elif [ "$(wc -l <"$TMP/err")" -ne 1 ] || ! grep -q "needs a display" "$TMP/err"; then
    fail "'$command' without a display: not one line that says so: $(cat "$TMP/err")"
  elif [ -s "$TMP/out" ] || [ -e "$TMP/run" ]; then
    fail "'$command' without a display ran something: $(cat "$TMP/out")"
  else
    echo "ok: no display: $(cat "$TMP/err")"
  fi
done

# --- under Xvfb -----------------------------------------------------------------------------
display=
for n in $(seq 91 120); do
  [ -e "/tmp/.X11-unix/X$n" ] || [ -e "/tmp/.X$n-lock" ] && continue
  Xvfb ":$n" -screen 0 1280x1024x24 -nolisten tcp >"$TMP/xvfb.log" 2>&1 &
  xvfb_pid=$!
  for _ in $(seq 50); do
    [ -e "/tmp/.X11-unix/X$n" ] && break
    sleep 0.1
  done
  if [ -e "/tmp/.X11-unix/X$n" ]; then
    display=":$n"
    break
  fi
  kill "$xvfb_pid" 2>/dev/null
  xvfb_pid=
done
[ -n "$display" ] || { echo "FAIL: cannot start Xvfb: $(cat "$TMP/xvfb.log")"; exit 1; }

# In real time the demo lasts long enough to be photographed while it moves.
DISPLAY=$display "$C" demo --view --real-time >"$TMP/demo.out" 2>"$TMP/demo.err" &
demo_pid=$!
shot="$TMP/shot.png"
took=0
for _ in $(seq 60); do
  sleep 0.5
  kill -0 "$demo_pid" 2>/dev/null || break
  # Once the window has drawn a few frames, a screenshot of its part of the display.
  if [ "$took" -eq 0 ] && [ "$(grep -c . "$TMP/demo.out")" -ge 1 ]; then
    ffmpeg -v error -y -f x11grab -video_size 1280x800 -i "$display" -frames:v 1 "$shot" && took=1
    break
  fi
done
if [ "$took" -eq 0 ]; then
  # The demo prints only when a move ends: photograph after a few seconds instead.
  sleep 3
  ffmpeg -v error -y -f x11grab -video_size 1280x800 -i "$display" -frames:v 1 "$shot" && took=1
fi
if ! kill -0 "$demo_pid" 2>/dev/null; then
  fail "the demo ended before the screenshot (exit $(wait "$demo_pid"; echo $?)): $(cat "$TMP/demo.err")"
fi
[ "$took" -eq 1 ] || fail "no screenshot of $display"
[ -n "${SHOT:-}" ] && [ -f "$shot" ] && cp "$shot" "$SHOT"
if [ -f "$shot" ]; then
  ffmpeg -v error -y -i "$shot" -f rawvideo -pix_fmt rgb24 "$TMP/shot.rgb"
  $PY - "$TMP/shot.rgb" 1280 800 <<'PY' || fail "the screenshot does not show the robot"
import sys
data = open(sys.argv[1], "rb").read()
w, h = int(sys.argv[2]), int(sys.argv[3])
assert len(data) == w * h * 3, len(data)
# MuJoCo's viewer draws the robot lit, over its dark default background (black to deep
# blue); an empty window, or one that never drew, is uniformly dark. The robot is what is
# bright and unsaturated (its white and grey shells) in the middle of the window.
def pixel(x, y):
    i = 3 * (y * w + x)
    return data[i], data[i + 1], data[i + 2]
bright = 0
total = 0
for y in range(h // 6, h - h // 8, 2):
    for x in range(w // 6, w - w // 6, 2):
        r, g, b = pixel(x, y)
        total += 1
        if min(r, g, b) > 90 and max(r, g, b) - min(r, g, b) < 60:
            bright += 1
share = bright / total
print(f"robot-like share of the window's middle: {share:.3f}")
sys.exit(0 if share > 0.02 else 1)
PY
fi
# Closing the demo (SIGTERM, as closing the window does through the same stop flag) ends it.
kill -TERM "$demo_pid" 2>/dev/null
wait "$demo_pid" 2>/dev/null
demo_pid=

if [ "$failures" -ne 0 ]; then
  echo "view_test: $failures failure(s)"
  exit 1
fi
echo "view_test: ok"
