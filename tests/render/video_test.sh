#!/usr/bin/env bash
# `curious render DIR --video FILE.mp4` (issue 17): an MP4 that ffprobe reads, with the
# duration and frame rate asked for, its frames showing the robot; the bounded default;
# and every bad input refused with one line before anything is rendered.
#   bash video_test.sh PATH_TO_CURIOUS
set -u
C=${1:?usage: video_test.sh PATH_TO_CURIOUS}
PY=/usr/bin/python3
TMP=$(mktemp -d "${TMPDIR:-/tmp}/video_test.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
failures=0
. "$(dirname "${BASH_SOURCE[0]}")/../lib/refusal.sh"

"$C" explore --experiment single-arm --transitions 12 --seed 2 --no-progress --out "$TMP/run" \
  >/dev/null 2>"$TMP/err" || { echo "FAIL: the run: $(cat "$TMP/err")"; exit 1; }

# probe FILE: "duration frame_rate frames width height"
probe() {
  ffprobe -v error -select_streams v:0 -count_frames \
    -show_entries stream=avg_frame_rate,nb_read_frames,width,height:format=duration \
    -of default=noprint_wrappers=1 "$1"
}

# 6 s of robot time at 2x and 10 fps: 3 s of video, 30 frames; its directories made.
if ! "$C" render "$TMP/run" --video "$TMP/clips/new/clip.mp4" --from 2 --to 8 --speed 2 \
  --fps 10 --width 320 --height 240 >"$TMP/out" 2>"$TMP/err"; then
  fail "render --video: $(cat "$TMP/err")"
else
  mv "$TMP/clips/new/clip.mp4" "$TMP/clip.mp4"
  info=$(probe "$TMP/clip.mp4")
  echo "$info" | tr '\n' ' '; echo
  echo "$info" | grep -qx "avg_frame_rate=10/1" || fail "frame rate is not 10: $info"
  echo "$info" | grep -qx "nb_read_frames=30" || fail "not 30 frames: $info"
  echo "$info" | grep -qx "width=320" || fail "width: $info"
  duration=$(echo "$info" | sed -n 's/^duration=//p')
  $PY -c "import sys; sys.exit(0 if abs(float(sys.argv[1]) - 3.0) < 0.05 else 1)" "$duration" ||
    fail "duration $duration, not 3 s"
  # The middle frame shows the robot: many pixels far from the plain background.
  ffmpeg -v error -i "$TMP/clip.mp4" -vf "select=eq(n\,15)" -frames:v 1 -f rawvideo \
    -pix_fmt rgb24 "$TMP/frame.rgb"
  $PY - "$TMP/frame.rgb" 320 240 <<'PY' || fail "the middle frame does not show the robot"
import sys
data = open(sys.argv[1], "rb").read()
w, h = int(sys.argv[2]), int(sys.argv[3])
assert len(data) == w * h * 3, len(data)
# The background is (242, 242, 242); the caption's box is at the top left. Count robot-like
# pixels below the caption: darker than the background by a margin.
rows = range(h // 3, h)
dark = sum(1 for y in rows for x in range(w)
           if sum(data[3 * (y * w + x) + c] for c in range(3)) < 3 * 200)
share = dark / (len(rows) * w)
print(f"robot share of the lower frame {share:.2f}")
sys.exit(0 if share > 0.02 else 1)
PY
fi

# The bounded default: the whole run in at most a minute of video (here the run is short,
# so real time), 30 fps.
if "$C" render "$TMP/run" --video "$TMP/default.mp4" --width 160 --height 120 \
  >"$TMP/out" 2>"$TMP/err"; then
  seconds=$(ffprobe -v error -show_entries format=duration -of csv=p=0 "$TMP/default.mp4")
  $PY -c "import sys; sys.exit(0 if 0 < float(sys.argv[1]) <= 61 else 1)" "$seconds" ||
    fail "the default clip lasts $seconds s"
else
  fail "render --video with defaults: $(cat "$TMP/err")"
fi

# refused ARGS... WHAT: exit non-zero, one line on stderr that says WHAT, no video.
refused() {
  local what=$1
  shift
  rm -f "$TMP/bad.mp4"
  if "$C" "$@" >"$TMP/out" 2>"$TMP/err"; then
    fail "'$*' succeeded"
  elif [ "$(wc -l <"$TMP/err")" -ne 1 ]; then
    fail "'$*' printed $(wc -l <"$TMP/err") lines: $(cat "$TMP/err")"
  elif ! grep -q -- "$what" "$TMP/err"; then
    fail "'$*': the error does not say '$what': $(cat "$TMP/err")"
  elif [ -e "$TMP/bad.mp4" ]; then
    fail "'$*' left a video"
  else
    echo "ok: $(cat "$TMP/err")"
  fi
}
refused "positive" render "$TMP/run" --video "$TMP/bad.mp4" --speed -1
refused "positive" render "$TMP/run" --video "$TMP/bad.mp4" --speed 0
refused "outside the run's trajectory" render "$TMP/run" --video "$TMP/bad.mp4" --from 1e6
refused "outside the run's trajectory" render "$TMP/run" --video "$TMP/bad.mp4" --to -5
refused "after --from" render "$TMP/run" --video "$TMP/bad.mp4" --from 5 --to 3
refused "more than an hour" render "$TMP/run" --video "$TMP/bad.mp4" --speed 0.001
refused "fps" render "$TMP/run" --video "$TMP/bad.mp4" --fps 0
refused "even" render "$TMP/run" --video "$TMP/bad.mp4" --width 321
refused "must end in .mp4" render "$TMP/run" --video "$TMP/bad.avi"
echo "not a directory" >"$TMP/afile"
refused "afile' is a file, not a directory" render "$TMP/run" --video "$TMP/afile/bad.mp4"
refused "speed" render "$TMP/run" --speed 2
refused "--speed: 'fast' is not a number" render "$TMP/run" --video "$TMP/bad.mp4" --speed fast

# A run made before trajectories (schema 1, its poses once a second in a table `poses`) is
# still read: a video of it; continuing it is refused in one line.
cp -r "$TMP/run" "$TMP/old"
rm -f "$TMP/old/run.lock" "$TMP/old/summary.json"
$PY - "$TMP/old/run.sqlite" <<'PY'
import sqlite3, sys
con = sqlite3.connect(sys.argv[1])
con.execute("ALTER TABLE trajectory RENAME TO poses")
con.execute("DELETE FROM poses WHERE rowid % 10 != 1")  # once a second
con.execute("PRAGMA user_version = 1")
con.commit()
PY
if "$C" render "$TMP/old" --video "$TMP/old.mp4" --width 160 --height 120 >"$TMP/out" 2>"$TMP/err"; then
  echo "ok: a schema-1 run renders: $(ffprobe -v error -show_entries format=duration -of csv=p=0 "$TMP/old.mp4") s"
else
  fail "a schema-1 run does not render: $(cat "$TMP/err")"
fi
rm -f "$TMP/bad.mp4"
refused "schema version 1" explore --resume "$TMP/old" --no-progress

if [ "$failures" -ne 0 ]; then
  echo "video_test: $failures failure(s)"
  exit 1
fi
echo "video_test: ok"
