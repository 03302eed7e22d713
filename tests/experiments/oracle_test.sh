#!/usr/bin/env bash
# The oracle model of a world and a run's missing information against it (issue 29), on a
# small world (the arm's shoulder pitch and elbow: 9 states, k 4) so that it runs in
# seconds: a build killed and resumed, or split into shards, gives the same oracle.json
# byte for byte; bad inputs get one line and write nothing.
#   bash oracle_test.sh SOURCE_DIR PATH_TO_CURIOUS
set -u
SRC=${1:?usage: oracle_test.sh SOURCE_DIR PATH_TO_CURIOUS}
CURIOUS=${2:?usage: oracle_test.sh SOURCE_DIR PATH_TO_CURIOUS}
PY=/usr/bin/python3
TMP=$(mktemp -d "${TMPDIR:-/tmp}/oracle_test.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
failures=0
. "$(dirname "${BASH_SOURCE[0]}")/../lib/refusal.sh"

SMALL=(--experiment single-arm --set "agents.right_arm.joints=[r_shoulder_pitch, r_elbow]"
       --set agents.right_arm.k=4)
ORACLE=(oracle "${SMALL[@]}" --repeats 2 --seed 3 --reference-transitions 40)

# One build, uninterrupted.
"$CURIOUS" "${ORACLE[@]}" --out "$TMP/whole" >"$TMP/whole.log" 2>&1 || { fail "oracle build"; cat "$TMP/whole.log"; }
[ -f "$TMP/whole/oracle.json" ] || fail "no oracle.json"
$PY - "$TMP/whole/oracle.json" <<'PYEOF' || fail "oracle.json's content"
import json, sys
o = json.load(open(sys.argv[1]))
assert o["format"] == "curious-oracle" and o["version"] == 1, o["format"]
assert o["repeats"] == 2 and o["seed"] == 3 and o["k"] == 4 and len(o["samples"]) == 9
# The corners' 5 possible goals (two tie for the last place), the edges' 4 or 5, the centre's 4.
assert len(o["entries"]) >= 9 * 4, len(o["entries"])
assert all(e["tries"] + e["start_misses"] == 2 for e in o["entries"])
assert sum(e["tries"] for e in o["entries"]) > 0
assert sum(len(s) for s in o["starts"]) == 40  # every reference transition's end
assert "spec" in o["metadata"] and "dynamics" in o["metadata"]
print("ok: oracle.json holds %d entries" % len(o["entries"]))
PYEOF

# Killed in the middle of its states, then resumed: the same file.
"$CURIOUS" "${ORACLE[@]}" --out "$TMP/killed" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  [ -f "$TMP/killed/states/state-0001.json" ] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.05
done
kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
[ -f "$TMP/killed/oracle.json" ] && echo "note: the build ended before it was killed"
"$CURIOUS" "${ORACLE[@]}" --out "$TMP/killed" >"$TMP/killed.log" 2>&1 || { fail "resume"; cat "$TMP/killed.log"; }
cmp -s "$TMP/whole/oracle.json" "$TMP/killed/oracle.json" && echo "ok: killed and resumed, the same oracle.json" \
  || fail "a killed and resumed build differs"

# In two shards, as two array tasks: the same file; the first shard merges nothing.
"$CURIOUS" "${ORACLE[@]}" --states 0-3 --out "$TMP/shards" >"$TMP/shard.log" 2>&1 || fail "shard 0-3"
[ -f "$TMP/shards/oracle.json" ] && fail "a shard merged before every state was done"
grep -q "4 of 9 done" "$TMP/shard.log" || { fail "shard progress"; cat "$TMP/shard.log"; }
"$CURIOUS" "${ORACLE[@]}" --states 4-8 --out "$TMP/shards" >/dev/null 2>&1 || fail "shard 4-8"
cmp -s "$TMP/whole/oracle.json" "$TMP/shards/oracle.json" && echo "ok: two shards, the same oracle.json" \
  || fail "a sharded build differs"

# Bad inputs: one line, nothing written.
refuses "0 repeats" oracle "${SMALL[@]}" --repeats 0 --out "$TMP/zero"
[ -e "$TMP/zero" ] && fail "--repeats 0 wrote $TMP/zero"
refuses "states 5-99" oracle "${SMALL[@]}" --repeats 2 --states 5-99 --out "$TMP/range"
[ -e "$TMP/range" ] && fail "--states 5-99 wrote $TMP/range"
refuses "another repeats" oracle "${SMALL[@]}" --repeats 3 --seed 3 --reference-transitions 40 --out "$TMP/whole"
refuses "no such agent" oracle "${SMALL[@]}" --agent torso --out "$TMP/agent"
[ -e "$TMP/agent" ] && fail "--agent torso wrote $TMP/agent"

# A run of the small world, judged: the CSV's columns, finite, falling.
"$CURIOUS" explore "${SMALL[@]}" --explorer random --transitions 120 --seed 2 --out "$TMP/run" --no-progress >/dev/null 2>&1 \
  || fail "explore"
"$CURIOUS" missing-information "$TMP/run" --oracle "$TMP/whole" --every 10 --out "$TMP/mi/mi.csv" >"$TMP/mi.out" 2>"$TMP/mi.err" \
  || { fail "missing-information"; cat "$TMP/mi.err"; }
cmp -s "$TMP/mi.out" "$TMP/mi/mi.csv" || fail "--out and stdout differ"
$PY - "$TMP/mi.out" <<'PYEOF' || fail "the missing information's CSV"
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert list(rows[0])[:5] == ["transition", "total", "untried", "deterministic", "varying"], list(rows[0])
t = [int(r["transition"]) for r in rows]
assert t[0] == 0 and t[-1] == 120 and t[1] == 10, t
total = [float(r["total"]) for r in rows]
assert all(math.isfinite(x) for x in total)
assert total[-1] < 0.5 * total[0], (total[0], total[-1])
for r in rows:
    parts = float(r["untried"]) + float(r["deterministic"]) + float(r["varying"])
    assert abs(parts - float(r["total"])) < 1e-6 * max(1.0, float(r["total"])), r
assert float(rows[0]["deterministic"]) == 0 and float(rows[0]["varying"]) == 0
print("ok: missing information %.2f -> %.2f nats over 120 transitions" % (total[0], total[-1]))
PYEOF
"$CURIOUS" report "$TMP/run" --oracle "$TMP/whole" --out "$TMP/figs" >/dev/null 2>"$TMP/report.err" \
  || { fail "report --oracle"; cat "$TMP/report.err"; }
[ -f "$TMP/figs/missing_information.png" ] && echo "ok: report draws missing_information.png" \
  || fail "report --oracle drew no missing_information.png"

# An oracle of another world or state space than the run's; a missing or corrupt oracle.
"$CURIOUS" explore "${SMALL[@]}" --imperfection 0 --transitions 5 --out "$TMP/ideal" --no-progress >/dev/null 2>&1 || fail "explore ideal"
refuses "imperfection differs" missing-information "$TMP/ideal" --oracle "$TMP/whole" --out "$TMP/x/mi.csv"
"$CURIOUS" explore --experiment single-arm --transitions 5 --out "$TMP/arm" --no-progress >/dev/null 2>&1 || fail "explore arm"
refuses "another world" missing-information "$TMP/arm" --oracle "$TMP/whole" --out "$TMP/x/mi.csv"
refuses "cannot open oracle" missing-information "$TMP/run" --oracle "$TMP/none" --out "$TMP/x/mi.csv"
mkdir -p "$TMP/corrupt" && head -c 300 "$TMP/whole/oracle.json" >"$TMP/corrupt/oracle.json"
refuses "not valid JSON" missing-information "$TMP/run" --oracle "$TMP/corrupt" --out "$TMP/x/mi.csv"
sed 's/"repeats":2/"repeats":0/' "$TMP/whole/oracle.json" >"$TMP/corrupt/oracle.json"
refuses "0 repeats" missing-information "$TMP/run" --oracle "$TMP/corrupt" --out "$TMP/x/mi.csv"
[ -e "$TMP/x" ] && fail "a refused missing-information wrote $TMP/x"

if [ "$failures" -ne 0 ]; then echo "$failures failures"; exit 1; fi
echo "all passed"
