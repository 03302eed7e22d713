#!/usr/bin/env bash
# Runs from someone else, and resumes onto changed dynamics (issue 27), from the command line:
#   - verify: a sound run (exit 0, one line), and status --verify; a tampered derived file,
#     a model that disagrees with the database's transitions, a truncated database, a
#     foreign SQLite database, a directory without one, an ended run without its summary and
#     a planted trigger: each exits non-zero with one
#     line naming the file at fault; a run made before digests still verifies;
#   - report and plan refuse the tampered run naming the file and export; export's files
#     then verify;
#   - the dynamics fingerprint: a run on a copy of robots/ is stopped (SIGTERM, it ends
#     interrupted), a gain of the copy's description is changed, and the resume is refused
#     naming the description, then accepted with --allow-changed-dynamics, which the run
#     records; a run without a fingerprint resumes with one line of warning.
#   bash verify_test.sh SOURCE_DIR PATH_TO_CURIOUS
set -u
SOURCE=${1:?usage: verify_test.sh SOURCE_DIR PATH_TO_CURIOUS}
CURIOUS=${2:?usage: verify_test.sh SOURCE_DIR PATH_TO_CURIOUS}
PY=/usr/bin/python3
TMP=$(mktemp -d "${TMPDIR:-/tmp}/verify_test.XXXXXX")
BACKGROUND=()
cleanup() {
  for pid in "${BACKGROUND[@]}"; do kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; done
  [ -n "${KEEP:-}" ] || rm -rf "$TMP"
}
trap cleanup EXIT
cp "$CURIOUS" "$TMP/curious"
C=$TMP/curious
failures=0
. "$(dirname "${BASH_SOURCE[0]}")/../lib/refusal.sh"

# SQL on DIR/run.sqlite, as another program would run it.
sql() {
  $PY - "$1/run.sqlite" "$2" <<'PY'
import sqlite3, sys
con = sqlite3.connect(sys.argv[1])
for row in con.execute(sys.argv[2]):
    print(*row)
con.commit()
PY
}

# Runs `curious ARGS...`; it must exit non-zero with one line on stderr holding each of
# the patterns given after --. Not tests/lib/refusal.sh's: it names each check and runs
# $C, a copy of the program.
refuses() {
  local name=$1; shift
  local args=() patterns=()
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do args+=("$1"); shift; done
  shift
  patterns=("$@")
  "$C" "${args[@]}" >"$TMP/$name.out" 2>"$TMP/$name.err"
  local rc=$?
  [ $rc -ne 0 ] || fail "$name: exit 0, expected a refusal (stdout '$(cat "$TMP/$name.out")')"
  [ "$(wc -l <"$TMP/$name.err")" -eq 1 ] || fail "$name: stderr is not one line: '$(cat "$TMP/$name.err")'"
  for pattern in "${patterns[@]}"; do
    grep -qF -- "$pattern" "$TMP/$name.err" || fail "$name: stderr lacks '$pattern': '$(cat "$TMP/$name.err")'"
  done
}

# --- verify --------------------------------------------------------------------------------
RUN=$TMP/run
"$C" explore --experiment single-arm --transitions 40 --seed 4 --out "$RUN" --no-progress \
  >"$TMP/run.out" 2>"$TMP/run.err" || fail "the run failed: $(cat "$TMP/run.err")"

"$C" verify "$RUN" >"$TMP/sound.out" 2>"$TMP/sound.err" || fail "verify of a sound run: $(cat "$TMP/sound.err")"
[ "$(wc -l <"$TMP/sound.out")" -eq 1 ] || fail "verify's verdict is not one line: '$(cat "$TMP/sound.out")'"
grep -qF "$RUN: sound: run.sqlite passes quick_check" "$TMP/sound.out" || fail "verify: '$(cat "$TMP/sound.out")'"
grep -qF "derived files match their digests" "$TMP/sound.out" || fail "verify checked no digests: '$(cat "$TMP/sound.out")'"
grep -qF "model.json agrees with 40 transitions" "$TMP/sound.out" || fail "verify checked no model: '$(cat "$TMP/sound.out")'"
# A run long enough that some action ended in a third state (neither where it started nor its
# goal): Algorithm 1 bins such an outcome at 1 and then counts it, so it holds 2 after one
# try. Verify once expected 1 and refused every run of a few hundred transitions.
LONG=$TMP/long
"$C" explore --experiment single-arm --transitions 300 --seed 1 --out "$LONG" --no-progress \
  >/dev/null 2>"$TMP/long.err" || fail "the long run failed: $(cat "$TMP/long.err")"
$PY - "$LONG/model.json" <<'PY' || fail "the long run has no outcome besides start and goal: the check below tests nothing"
import json, sys
model = json.load(open(sys.argv[1]))
third = [e for e in model["state_actions"] if e["tries"] > 0 and
         any(o["state"] not in (e["state"], e["goal"]) for o in e["outcomes"])]
sys.exit(0 if third else 1)
PY
"$C" verify "$LONG" >"$TMP/long.out" 2>&1 || fail "verify of a sound run with third outcomes: $(cat "$TMP/long.out")"
"$C" status "$RUN" --verify >"$TMP/status.out" 2>&1 || fail "status --verify: $(cat "$TMP/status.out")"
grep -qF "$RUN: sound:" "$TMP/status.out" || fail "status --verify gives no verdict: '$(cat "$TMP/status.out")'"

# A tampered derived file: one byte more in the model (still valid JSON).
cp -r "$RUN" "$TMP/tampered"
echo >>"$TMP/tampered/model.json"
refuses verify_tampered verify "$TMP/tampered" -- "$TMP/tampered/model.json does not match its recorded digest"
refuses status_tampered status "$TMP/tampered" --verify -- "$TMP/tampered/model.json"
refuses report_tampered report "$TMP/tampered" -- "$TMP/tampered/model.json does not match its recorded digest" \
  "curious export $TMP/tampered --out D"
refuses plan_tampered plan --model "$TMP/tampered" --trials 1 -- "$TMP/tampered/model.json does not match its recorded digest"
[ ! -d "$TMP/tampered/figures" ] || fail "report drew the tampered run"
"$C" export "$TMP/tampered" --out "$TMP/exported" >/dev/null 2>"$TMP/export.err" || fail "export: $(cat "$TMP/export.err")"
"$C" verify "$TMP/exported" >"$TMP/exported.out" 2>&1 || fail "export's files do not verify: $(cat "$TMP/exported.out")"
cmp -s "$RUN/model.json" "$TMP/exported/model.json" || fail "export's model differs from the run's"
cmp -s "$RUN/transitions.csv" "$TMP/exported/transitions.csv" || fail "export's transitions differ from the run's"
refuses export_twice export "$TMP/tampered" --out "$TMP/exported" -- "already holds a run database"

# A model that disagrees with the transitions, its digests matching: a row removed.
cp -r "$RUN" "$TMP/disagrees"
sql "$TMP/disagrees" "DELETE FROM transitions WHERE n = 40" >/dev/null
refuses verify_disagrees verify "$TMP/disagrees" -- "$TMP/disagrees/model.json disagrees with the run database" "tries"

# An ended run whose summary.json is gone: not "has not ended", whatever else was edited.
cp -r "$RUN" "$TMP/nosummary"
rm "$TMP/nosummary/summary.json"
echo >>"$TMP/nosummary/model.json"
refuses verify_nosummary verify "$TMP/nosummary" -- "$TMP/nosummary/summary.json is missing"

# A planted trigger in plain SQL (it would delete committed rows on a resume's inserts).
cp -r "$RUN" "$TMP/trigger"
sql "$TMP/trigger" "CREATE TRIGGER eat AFTER INSERT ON transitions BEGIN DELETE FROM transitions; END" >/dev/null
refuses verify_trigger verify "$TMP/trigger" -- "holds a trigger 'eat'"
refuses resume_trigger explore --resume "$TMP/trigger" -- "holds a trigger 'eat'"

# A truncated database.
cp -r "$RUN" "$TMP/truncated"
rm -f "$TMP/truncated"/run.sqlite-*
truncate -s $(($(stat -c %s "$TMP/truncated/run.sqlite") / 2)) "$TMP/truncated/run.sqlite"
refuses verify_truncated verify "$TMP/truncated" -- "$TMP/truncated/run.sqlite"

# A foreign SQLite database, and none.
mkdir -p "$TMP/foreign"
$PY -c "import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); c.execute('CREATE TABLE addresses (name TEXT)'); c.commit()" "$TMP/foreign/run.sqlite"
refuses verify_foreign verify "$TMP/foreign" -- "$TMP/foreign/run.sqlite' is not a curious run database"
mkdir -p "$TMP/empty"
refuses verify_none verify "$TMP/empty" -- "'$TMP/empty' holds no run database (run.sqlite)"

# A run made before digests: its files are not checked against digests, its models are.
cp -r "$RUN" "$TMP/old"
sql "$TMP/old" "DROP TABLE derived_files" >/dev/null
"$C" verify "$TMP/old" >"$TMP/old.out" 2>&1 || fail "a run made before digests does not verify: $(cat "$TMP/old.out")"
grep -qF "made before digests" "$TMP/old.out" || fail "verify of an old run: '$(cat "$TMP/old.out")'"
grep -qF "model.json agrees with 40 transitions" "$TMP/old.out" || fail "verify of an old run: '$(cat "$TMP/old.out")'"

# --- the dynamics fingerprint ---------------------------------------------------------------
cp -r "$SOURCE/robots" "$TMP/robots"
FP=$TMP/fp
"$C" --robots "$TMP/robots" explore --experiment single-arm --transitions 300 --seed 4 \
  --out "$FP" --no-progress >"$TMP/fp.out" 2>"$TMP/fp.err" &
pid=$!
BACKGROUND+=("$pid")
for _ in $(seq 600); do
  kill -0 "$pid" 2>/dev/null || break
  [ -s "$FP/run.sqlite" ] && [ "$(sql "$FP" "SELECT count(*) FROM transitions" 2>/dev/null)" -ge 10 ] 2>/dev/null && break
  sleep 0.2
done
kill -TERM "$pid"
wait "$pid"
rc=$?
[ $rc -eq 130 ] || fail "the stopped run exited $rc, expected 130 (interrupted): $(cat "$TMP/fp.err")"
[ "$(sql "$FP" "SELECT value FROM meta WHERE key = 'ended'")" = interrupted ] || fail "the stopped run did not end interrupted"
[ -n "$(sql "$FP" "SELECT value FROM meta WHERE key = 'dynamics.robot_description_sha256'")" ] || fail "the run has no fingerprint"
cp -r "$FP" "$TMP/fp_old"
sed -i 's/{joints: \[r_elbow, l_elbow\], kp: 120,/{joints: [r_elbow, l_elbow], kp: 121,/' "$TMP/robots/icub/robot.yaml"
cmp -s "$SOURCE/robots/icub/robot.yaml" "$TMP/robots/icub/robot.yaml" && fail "the gain was not changed"
DESCRIPTION=$(realpath "$TMP/robots/icub/robot.yaml")
refuses resume_changed --robots "$TMP/robots" explore --resume "$FP" --transitions 150 --no-progress -- \
  "resume: the robot description changed since the run began ($DESCRIPTION)" \
  "--allow-changed-dynamics to resume anyway"
[ "$(sql "$FP" "SELECT value FROM meta WHERE key = 'ended'")" = interrupted ] || fail "the refused resume touched the run"
"$C" --robots "$TMP/robots" explore --resume "$FP" --transitions 150 --no-progress --allow-changed-dynamics \
  >"$TMP/allowed.out" 2>"$TMP/allowed.err" || fail "--allow-changed-dynamics: $(cat "$TMP/allowed.err")"
grep -qF "resumed anyway" "$TMP/allowed.err" || fail "no warning of the allowed change: '$(cat "$TMP/allowed.err")'"
sql "$FP" "SELECT value FROM meta WHERE key = 'dynamics.changes'" | grep -qF "the robot description changed" ||
  fail "the allowed change is not recorded: '$(sql "$FP" "SELECT value FROM meta WHERE key = 'dynamics.changes'")'"
"$C" verify "$FP" >/dev/null 2>&1 || fail "the resumed run does not verify"
refuses allow_without_resume explore --experiment single-arm --out "$TMP/new" --allow-changed-dynamics -- \
  "--allow-changed-dynamics applies to --resume only"

# A run made before fingerprints resumes, with one line of warning.
sql "$TMP/fp_old" "DELETE FROM meta WHERE key LIKE 'dynamics.%'" >/dev/null
"$C" --robots "$TMP/robots" explore --resume "$TMP/fp_old" --transitions 150 --no-progress \
  >"$TMP/old_resume.out" 2>"$TMP/old_resume.err" || fail "a run without a fingerprint: $(cat "$TMP/old_resume.err")"
[ "$(grep -c . "$TMP/old_resume.err")" -eq 1 ] && grep -qF "predates the dynamics fingerprint" "$TMP/old_resume.err" ||
  fail "a run without a fingerprint: stderr '$(cat "$TMP/old_resume.err")'"

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "verify and fingerprint: all passed"
