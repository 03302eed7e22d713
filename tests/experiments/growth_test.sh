#!/usr/bin/env bash
# Growing the state space from the command line (issue 16):
#  - growth off is today's run: the transitions and models of two short runs have the
#    SHA-256 digests that the build before growth existed (f292e1b, this machine: Debian 12,
#    x86-64, MuJoCo 2.2.2) gave;
#  - growth on: states added, counted in summary.json and growth.json, model file version 3,
#    the max_states bound kept;
#  - bad growth keys, budgets and targets are refused with one line;
#  - plan --target gives its measures.
#   bash growth_test.sh PATH_TO_CURIOUS
set -u
CURIOUS=${1:?usage: growth_test.sh PATH_TO_CURIOUS}
TMP=$(mktemp -d "${TMPDIR:-/tmp}/growth_test.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
PY=/usr/bin/python3
failures=0
. "$(dirname "${BASH_SOURCE[0]}")/../lib/refusal.sh"

# digest RUN FILE EXPECTED
digest() {
  local got
  got=$(sha256sum "$1/$2" | cut -d' ' -f1)
  if [ "$got" = "$3" ]; then echo "ok: $2 of $1 is today's"; else fail "$1/$2 digest $got, expected $3"; fi
}

"$CURIOUS" explore --experiment single-arm --transitions 300 --seed 7 --out "$TMP/arm" \
  --no-progress >/dev/null 2>&1 || fail "single-arm run"
digest "$TMP/arm" transitions.csv dd1c951b4073bbf9a40aa8f77b0cf1186bfdadc5c3dfb329701a5c81562952d8
digest "$TMP/arm" model.json 96057df8e668167ba03ba217f35c6b8688400f1d6b05ea1bd188367194f2746d
"$CURIOUS" explore --experiment table --transitions 40 --seed 3 --out "$TMP/table" \
  --no-progress >/dev/null 2>&1 || fail "table run"
digest "$TMP/table" transitions_left_arm.csv 4ea1b2d16ffd92f131a03c09ce4c71fc056a4b308549af55d0efb3bc68268a94
digest "$TMP/table" transitions_right_arm.csv 6765e74385da088c1d59d782b99be6d4e8c847a37944e47faeefaf122fd42de1
digest "$TMP/table" transitions_torso.csv 78008781070008df6b5f9a66a44ad1d72e532d98681565a695b38c0923b452d6
digest "$TMP/table" model_left_arm.json b98163bf6d8e4d4c73225bbfa9a5a3e450f40a001db9305072fdbcdbb3815687
digest "$TMP/table" model_right_arm.json bba9e13c7e31929e2961aab0423f28da9e91776a1eacc55696200a6f3b1cc232
digest "$TMP/table" model_torso.json 514953bf6e1b6b357105b0ca29669e32cb58b2431004d2bfff12fb84cae62e9f
[ -e "$TMP/arm/growth.json" ] && fail "a run without growth wrote growth.json"

# Growth on: seed 7 adds states within 300 transitions (at 92, 151 and 281).
"$CURIOUS" explore --experiment single-arm --transitions 300 --seed 7 --grow --out "$TMP/grown" \
  --no-progress >/dev/null 2>&1 || fail "growing run"
"$CURIOUS" explore --experiment single-arm --transitions 300 --seed 7 \
  --set agents.right_arm.grow.max_states=82 --out "$TMP/bounded" --no-progress >/dev/null 2>&1 ||
  fail "bounded growing run"
$PY - "$TMP/grown" "$TMP/bounded" <<'PYEOF' || failures=$((failures + 1))
import json, sys
grown, bounded = sys.argv[1], sys.argv[2]
s = json.load(open(grown + "/summary.json"))
events = json.load(open(grown + "/growth.json"))["events"]
model = json.load(open(grown + "/model.json"))
assert s["states_added"] > 0, s["states_added"]
assert s["states_total"] == 81 + s["states_added"], (s["states_total"], s["states_added"])
assert len(events) == s["states_added"], (len(events), s["states_added"])
assert [e["state"] for e in events] == list(range(81, 81 + len(events)))
assert all(e["nearest_distance"] >= 0.08 and e["support"] >= 3 for e in events), events
assert model["version"] == 3 and model["initial_states"] == 81, (model["version"],)
assert len(model["samples"]) == s["states_total"]
assert len(model["state_actions"]) == sum(len(g) for g in model["goals"]) == s["state_actions_total"]
assert any(len(g) > 16 for g in model["goals"]), "no state gained an action"
b = json.load(open(bounded + "/summary.json"))
assert b["states_total"] == 82 and b["growth"]["max_states"] == 82, b["states_total"]
print("ok: growth adds", s["states_added"], "states, logged, model version 3; max_states kept")
PYEOF

# refuses WHAT ARGS...: non-zero exit, one line on stderr mentioning WHAT. Not
# tests/lib/refusal.sh's: this one does not require an empty stdout.
refuses() {
  local what=$1; shift
  "$CURIOUS" "$@" >"$TMP/out" 2>"$TMP/err"
  local rc=$?
  if [ "$rc" -eq 0 ]; then fail "'$*' exited 0"
  elif [ "$(wc -l <"$TMP/err")" -ne 1 ]; then fail "'$*' printed $(wc -l <"$TMP/err") lines"; cat "$TMP/err"
  elif ! grep -qi -- "$what" "$TMP/err"; then fail "'$*' does not mention '$what': $(cat "$TMP/err")"
  else echo "ok: $* -> $(cat "$TMP/err")"; fi
}
refuses "min_spacing" explore --experiment single-arm --set agents.right_arm.grow.min_spacing=0 \
  --out "$TMP/x"
refuses "frequency" explore --experiment single-arm --set agents.right_arm.grow.frequency=2 \
  --out "$TMP/x"
refuses "max_states" explore --experiment single-arm --set agents.right_arm.grow.max_states=40 \
  --out "$TMP/x"
refuses "robot-seconds" explore --experiment single-arm --robot-seconds -3 --out "$TMP/x"
refuses "4 joints" plan --model "$TMP/grown" --target "10 20"
refuses "not an angle" plan --model "$TMP/grown" --target "10 x 3 4"
refuses "not a valid configuration" plan --model "$TMP/grown" --target "-200 20 10 50"
refuses "--goal" plan --model "$TMP/grown" --target random --goal 3
refuses "--off-plan-cost" plan --model "$TMP/grown" --target random --off-plan-cost 1
# --tolerance now applies to plan trials too (reach within tolerance): only its range is refused.
refuses "--tolerance: 0 is out of range" plan --model "$TMP/grown" --tolerance 0

"$CURIOUS" plan --model "$TMP/grown" --target "-40 30 20 50" --trials 2 >"$TMP/plan.json" 2>"$TMP/err" ||
  fail "plan --target: $(cat "$TMP/err")"
$PY - "$TMP/plan.json" <<'PYEOF' || failures=$((failures + 1))
import json, sys
r = json.load(open(sys.argv[1]))
assert r["states"] > 81 and r["trials"] == 2 and len(r["runs"]) == 2
for run in r["runs"]:
    assert run["target_deg"] == [-40, 30, 20, 50]
    assert run["within_tolerance"] == (run["final_distance_deg"] <= r["tolerance_deg"])
    assert run["robot_seconds"] > 0
    # Plan trials' closed loop: each step that ended off plan is set aside once at most.
    assert isinstance(run["set_aside"], int) and 0 <= run["set_aside"] <= run["steps"]
    # The direct move is one action, ending by the reactive layer's timeout at the latest.
    assert 0 < run["direct_robot_seconds"] <= 20.5
assert abs(r["direct_mean_robot_seconds"] -
           sum(x["direct_robot_seconds"] for x in r["runs"]) / len(r["runs"])) < 1e-9
print("ok: plan --target measures", r["within"], "of", r["trials"], "within", r["tolerance_deg"], "deg")
PYEOF

# Plan trials on a table run whose agents grow, with the torso wandering: the wandering
# part keeps the space it explored with (its growth is the run's), so every trial returns
# to the same start.
"$CURIOUS" explore --experiment table --grow --transitions 40 --seed 2 --out "$TMP/table-grown" \
  --no-progress >/dev/null 2>&1 || fail "growing table run"
if "$CURIOUS" plan --model "$TMP/table-grown" --agent right_arm --disturb torso --trials 3 \
  --planner graph >"$TMP/plan-grown.json" 2>"$TMP/err" &&
  /usr/bin/python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); assert r["disturb_moves"] > 0 and r["trials"] == 3 and r["tolerance_deg"] == 5, r' \
    "$TMP/plan-grown.json" 2>>"$TMP/err"; then
  echo "ok: plan trials with a growing run's torso wandering"
else
  fail "plan --disturb on a growing run: $(tail -3 "$TMP/err")"
fi

# The report of a grown run: its figures, but no reward decay, whose snapshots are indexed
# as the space was at their time, and a line saying so.
if "$CURIOUS" report "$TMP/grown" --out "$TMP/grown-figs" >/dev/null 2>"$TMP/err" &&
  [ -f "$TMP/grown-figs/mdp.png" ] && [ ! -e "$TMP/grown-figs/reward_decay.png" ] &&
  grep -q "reward decay not drawn for a grown space" "$TMP/err"; then
  echo "ok: report of a grown run, without reward decay"
else
  fail "report of a grown run: $(cat "$TMP/err")"
fi

if [ "$failures" -ne 0 ]; then echo "growth_test: $failures failures"; exit 1; fi
echo "growth_test: ok"
