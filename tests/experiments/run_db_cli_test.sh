#!/usr/bin/env bash
# The run database's failures, from the command line (issue 11): each gives one line on
# stderr and a non-zero exit, and loses nothing committed.
#   - a corrupt run.sqlite (random bytes; a run's database with pages overwritten) and a
#     foreign SQLite file, under explore --resume, render, report and plan --model;
#   - explore --out on a directory holding a killed partial run, without --overwrite;
#   - a second writer while a run goes: explore --resume, and explore --out --overwrite;
#   - explore --resume with a flag contradicting the run (refused, naming the spec key) and
#     with the run's own value (accepted; the run then equals the uninterrupted one);
#   - a full disk: explore under a file-size limit (ulimit -f), as it comes, and with
#     SIGXFSZ ignored (what a real full disk, ENOSPC, gives); then the database opens with
#     every transition a reader saw committed, and a resume without the limit ends equal,
#     byte for byte, to the uninterrupted run.
#   bash run_db_cli_test.sh SOURCE_DIR PATH_TO_CURIOUS
set -u
SOURCE=${1:?usage: run_db_cli_test.sh SOURCE_DIR PATH_TO_CURIOUS}
CURIOUS=${2:?usage: run_db_cli_test.sh SOURCE_DIR PATH_TO_CURIOUS}
PY=/usr/bin/python3
TMP=$(mktemp -d "${TMPDIR:-/tmp}/run_db_cli_test.XXXXXX")
BACKGROUND=()
cleanup() {
  for pid in "${BACKGROUND[@]}"; do kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; done
  rm -rf "$TMP"
}
trap cleanup EXIT
# One binary for the whole test, even if the build tree is rebuilt meanwhile.
cp "$CURIOUS" "$TMP/curious"
C=$TMP/curious
failures=0
. "$(dirname "${BASH_SOURCE[0]}")/../lib/refusal.sh"
RUN=(--transitions 300 --seed 4)

# The committed transitions of DIR, one line each (every column), in (agent, n) order.
dump() {
  $PY - "$1/run.sqlite" <<'PY'
import signal, sqlite3, sys
signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # read by head
con = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
for row in con.execute("SELECT agent, n, state, action, goal, outcome, ending, start_robot_s,"
                       " duration_s, reward, hex(start_deg), hex(final_deg), events"
                       " FROM transitions ORDER BY agent, n"):
    print(*row)
PY
}
count() { dump "$1" 2>/dev/null | wc -l; }
# The trajectory's rows, bit for bit (hex of the joint vectors).
dump_trajectory() {
  $PY - "$1/run.sqlite" <<'PY'
import sqlite3, sys
con = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
for row in con.execute("SELECT robot_s, hex(q_deg) FROM trajectory ORDER BY robot_s, rowid"):
    print(*row)
PY
}
# Waits until DIR's database holds at least N transitions (or PID ended); 0 if it does.
wait_for() {
  local dir=$1 n=$2 pid=$3
  for _ in $(seq 600); do
    kill -0 "$pid" 2>/dev/null || return 1
    [ -s "$dir/run.sqlite" ] && [ "$(count "$dir")" -ge "$n" ] && return 0
    sleep 0.05
  done
  return 1
}
# Starts `explore ARGS --out DIR` and kills it with SIGKILL once N transitions are committed.
partial_run() {
  local dir=$1 n=$2; shift 2
  "$C" explore --no-progress "$@" --out "$dir" >/dev/null 2>&1 &
  local pid=$!
  wait_for "$dir" "$n" "$pid" || fail "partial run $dir: never reached $n transitions"
  kill -9 "$pid"; wait "$pid" 2>/dev/null
}
# refuses WHAT ARGS...: curious exits non-zero (not by a signal) with exactly one line on
# stderr that mentions WHAT (an extended regular expression). Not tests/lib/refusal.sh's:
# it matches case-sensitively, tells a signal from a refusal and allows stdout.
refuses() {
  local what=$1; shift
  "$C" "$@" >"$TMP/out" 2>"$TMP/err"
  local rc=$? lines
  lines=$(wc -l <"$TMP/err")
  if [ "$rc" -eq 0 ]; then
    fail "'$*' exited 0"
  elif [ "$rc" -ge 128 ]; then
    fail "'$*' was killed by signal $((rc - 128)); stderr: $(cat "$TMP/err")"
  elif [ "$lines" -ne 1 ]; then
    fail "'$*' printed $lines lines on stderr: $(cat "$TMP/err")"
  elif ! grep -Eq -- "$what" "$TMP/err"; then
    fail "'$*': the error does not say '$what': $(cat "$TMP/err")"
  else
    echo "ok: $* -> $(cat "$TMP/err")"
  fi
}
# same_as_reference DIR WHAT: DIR's files and transitions rows equal the uninterrupted run's.
same_as_reference() {
  local dir=$1 what=$2 name ok=1
  for file in "$TMP/ref"/transitions*.csv "$TMP/ref"/rewards*.csv "$TMP/ref"/model*.json; do
    name=$(basename "$file")
    cmp -s "$file" "$dir/$name" || { fail "$what: $name differs from the uninterrupted run's"; ok=0; }
  done
  [ "$(dump "$dir")" = "$(dump "$TMP/ref")" ] || { fail "$what: transitions rows differ from the uninterrupted run's"; ok=0; }
  [ "$(dump_trajectory "$dir")" = "$(dump_trajectory "$TMP/ref")" ] || { fail "$what: trajectory rows differ from the uninterrupted run's"; ok=0; }
  [ "$ok" -eq 1 ] && echo "ok: $what: files, transitions and trajectory rows equal the uninterrupted run's"
}

"$C" explore --no-progress "${RUN[@]}" --out "$TMP/ref" >/dev/null 2>"$TMP/err" ||
  { fail "the uninterrupted run: $(cat "$TMP/err")"; exit 1; }

# --- a corrupt or foreign database --------------------------------------------------------
mkdir "$TMP/random" "$TMP/foreign"
head -c 65536 /dev/urandom >"$TMP/random/run.sqlite"
$PY -c "import sqlite3, sys; c = sqlite3.connect(sys.argv[1]); c.execute('CREATE TABLE notes (x TEXT)'); c.execute(\"INSERT INTO notes VALUES ('mine')\"); c.commit()" "$TMP/foreign/run.sqlite"
partial_run "$TMP/pages" 60 "${RUN[@]}"
$PY - "$TMP/pages/run.sqlite" <<'PY'
import os, sqlite3, sys
# The killed run's commits are in its WAL: move them into the file, then overwrite pages 9-12
# of it (its header intact).
con = sqlite3.connect(sys.argv[1])
con.execute("PRAGMA wal_checkpoint(TRUNCATE)")
con.close()
size = os.path.getsize(sys.argv[1])
assert size > 16 * 4096, size
with open(sys.argv[1], "r+b") as f:
    f.seek(8 * 4096)
    f.write(os.urandom(4 * 4096))
PY
for d in random foreign pages; do
  case $d in
    random) what="run\.sqlite' is not a SQLite database" ;;
    foreign) what="run\.sqlite' is not a curious run database" ;;
    pages) what="run\.sqlite' is corrupt" ;;
  esac
  before=$(sha256sum <"$TMP/$d/run.sqlite")
  refuses "$what" explore --resume "$TMP/$d" --no-progress
  refuses "$what" render "$TMP/$d" --out "$TMP/$d-figures"
  refuses "$what" report "$TMP/$d"
  refuses "$what" plan --model "$TMP/$d" --trials 2
  [ "$(sha256sum <"$TMP/$d/run.sqlite")" = "$before" ] || fail "$d: run.sqlite was changed"
  [ -e "$TMP/$d/summary.json" ] && fail "$d: a summary.json was written"
done

# --- a transition whose ending is none of settled, blocked, timeout ------------------------
partial_run "$TMP/ending" 60 "${RUN[@]}"
$PY -c "import sqlite3, sys; c = sqlite3.connect(sys.argv[1]); c.execute(\"UPDATE transitions SET ending = 'stuck' WHERE n = 3\"); c.commit()" "$TMP/ending/run.sqlite"
before=$(sha256sum <"$TMP/ending/run.sqlite")
refuses "unknown ending 'stuck'" explore --resume "$TMP/ending" --no-progress
[ "$(sha256sum <"$TMP/ending/run.sqlite")" = "$before" ] || fail "ending: run.sqlite was changed"

# --- explore --out on a killed partial run, without --overwrite -----------------------------
partial_run "$TMP/partial" 100 --transitions 2000 --seed 4
before=$(dump "$TMP/partial")
echo "partial run: $(count "$TMP/partial") transitions committed when killed"
refuses "--resume" explore --no-progress --transitions 2000 --seed 4 --out "$TMP/partial"
refuses "--resume" explore --no-progress --out "$TMP/partial"
[ "$(dump "$TMP/partial")" = "$before" ] ||
  fail "explore --out on a partial run changed its transitions ($(echo "$before" | wc -l) before, $(count "$TMP/partial") after)"

# --- a second writer ------------------------------------------------------------------------
"$C" explore --no-progress --transitions 2000 --seed 4 --out "$TMP/busy" >/dev/null 2>"$TMP/busy.err" &
writer=$!
BACKGROUND+=("$writer")
if wait_for "$TMP/busy" 20 "$writer"; then
  before=$(dump "$TMP/busy")
  refuses "in use" explore --resume "$TMP/busy" --no-progress
  refuses "in use" explore --no-progress --transitions 2000 --seed 4 --out "$TMP/busy" --overwrite
  kill -0 "$writer" 2>/dev/null || fail "the running run ended while refusing the second writer: $(cat "$TMP/busy.err")"
  [ -s "$TMP/busy/run.sqlite" ] || fail "the running run's run.sqlite is gone"
  after=$(dump "$TMP/busy")
  n_before=$(echo "$before" | wc -l)
  [ "$(echo "$after" | head -n "$n_before")" = "$before" ] ||
    fail "the running run's committed transitions changed under a second writer"
  sleep 0.5
  [ "$(count "$TMP/busy")" -gt "$(echo "$after" | wc -l)" ] ||
    fail "the running run commits no more after the second writer was refused"
  echo "ok: the running run went on: $n_before transitions before the second writers, $(count "$TMP/busy") now"
else
  fail "the run in busy never committed 20 transitions: $(cat "$TMP/busy.err")"
fi
kill -9 "$writer" 2>/dev/null; wait "$writer" 2>/dev/null

# --- resume with a contradicting flag, and with the run's own -------------------------------
partial_run "$TMP/flags" 80 "${RUN[@]}"
before=$(dump "$TMP/flags")
contradicts="contradicts the run in '$TMP/flags' \(its settings are in its spec\.yaml\); only transitions may change"
refuses "^curious: resume: seed $contradicts" explore --resume "$TMP/flags" --no-progress --seed 9
refuses "resume: explorer\.kind $contradicts" explore --resume "$TMP/flags" --no-progress --explorer random
refuses "resume: reactive\.damping $contradicts" explore --resume "$TMP/flags" --no-progress --set reactive.damping=30
refuses "resume: agents\.[a-z_]+\.k $contradicts" explore --resume "$TMP/flags" --no-progress --k 8
refuses "resume: transitions 10 is fewer than the [0-9]+ transitions agent" explore --resume "$TMP/flags" --no-progress --transitions 10
[ "$(dump "$TMP/flags")" = "$before" ] || fail "a refused resume changed the committed transitions"
if "$C" explore --resume "$TMP/flags" --no-progress --seed 4 >/dev/null 2>"$TMP/err"; then
  echo "ok: explore --resume DIR --seed 4 (the run's own seed) is accepted"
  same_as_reference "$TMP/flags" "resumed with --seed 4"
else
  fail "explore --resume DIR --seed 4 (the run's own seed) was refused: $(cat "$TMP/err")"
fi

# --- a full disk ----------------------------------------------------------------------------
# disk_full NAME TRAP: explore under a 600 KB file-size limit (the database cannot grow past
# a few commits); TRAP is run first in the limited shell ('' or "trap '' XFSZ").
disk_full() {
  local name=$1 dir=$TMP/$1 setup=$2
  (
    ulimit -f 600
    eval "$setup"
    exec "$C" explore --no-progress "${RUN[@]}" --out "$dir"
  ) >/dev/null 2>"$TMP/$name.err" &
  local pid=$!
  # A reader watches the commits while it runs: all it saw must still be there after.
  local seen=0 c
  while kill -0 "$pid" 2>/dev/null; do
    c=$(count "$dir")
    [ "$c" -gt "$seen" ] && seen=$c
    sleep 0.01
  done
  wait "$pid"
  local rc=$? lines
  lines=$(wc -l <"$TMP/$name.err")
  if [ "$rc" -eq 0 ]; then
    fail "$name: explore under ulimit -f 600 exited 0"
  elif [ "$rc" -ge 128 ]; then
    fail "$name: explore under ulimit -f 600 was killed by signal $((rc - 128)) ($(kill -l "$rc")), exit $rc, stderr: '$(cat "$TMP/$name.err")'"
  elif [ "$lines" -ne 1 ] || ! grep -q "disk full" "$TMP/$name.err"; then
    fail "$name: explore under ulimit -f 600 (exit $rc) did not give one 'disk full' line: $(cat "$TMP/$name.err")"
  else
    echo "ok: $name: exit $rc: $(cat "$TMP/$name.err")"
  fi
  local check
  check=$($PY - "$dir/run.sqlite" <<'PY'
import sqlite3, sys
con = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
print(con.execute("PRAGMA quick_check").fetchone()[0], con.execute("SELECT count(*) FROM transitions").fetchone()[0])
PY
  )
  local n=${check#* }
  if [ "${check%% *}" != ok ]; then
    fail "$name: the database does not open cleanly after the full disk: $check"
  elif [ "$n" -lt "$seen" ] || [ "$n" -lt 1 ]; then
    fail "$name: a reader saw $seen transitions committed, the database holds $n"
  elif [ "$(dump "$dir")" != "$(dump "$TMP/ref" | head -n "$n")" ]; then
    fail "$name: the $n committed transitions are not the uninterrupted run's first $n"
  else
    echo "ok: $name: the database opens, with the $n transitions committed (a reader saw $seen)"
  fi
  if "$C" explore --resume "$dir" --no-progress >/dev/null 2>"$TMP/err"; then
    same_as_reference "$dir" "$name, resumed without the limit"
  else
    fail "$name: explore --resume without the limit failed: $(cat "$TMP/err")"
  fi
}
disk_full disk-full ""
disk_full disk-full-sigxfsz-ignored "trap '' XFSZ"

if [ "$failures" -ne 0 ]; then
  echo "run_db_cli_test: $failures failure(s)"
  exit 1
fi
echo "run_db_cli_test: ok"
