#!/usr/bin/env bash
# The command line refuses bad input with one line on stderr and a non-zero exit, and
# nothing is written or moved:  bash cli_test.sh PATH_TO_CURIOUS
set -u
CURIOUS=${1:?usage: cli_test.sh PATH_TO_CURIOUS}
TMP=$(mktemp -d "${TMPDIR:-/tmp}/cli_test.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
failures=0

# refuses WHAT ARGS... (tests/lib/refusal.sh): the command exits non-zero, prints exactly
# one line on stderr mentioning WHAT, and nothing on stdout.
. "$(dirname "${BASH_SOURCE[0]}")/../lib/refusal.sh"

refuses "subcommand" 
refuses "frobnicate" frobnicate
refuses "transitions" explore --transitions -5 --out "$TMP/a"
refuses "transitions" explore --transitions nan --out "$TMP/a"
refuses "explorer" explore --explorer greedy --out "$TMP/a"
# An explorer written in Python: only curious.explore can run it; a name only with it.
refuses "curious.explore" explore --experiment single-arm --set explorer.kind=external \
  --set explorer.name=count-bonus --out "$TMP/a"
refuses "needs its name" explore --experiment single-arm --set explorer.kind=external --out "$TMP/a"
refuses "only an external explorer" explore --experiment single-arm --set explorer.name=x --out "$TMP/a"
refuses "out" explore --transitions 5
refuses "experiment" explore --experiment maze --out "$TMP/a"
# Missing parents of --out are made (below); only a file in the way refuses.
echo "not a directory" >"$TMP/afile"
refuses "afile' is a file, not a directory" explore --transitions 5 --out "$TMP/afile/run"
refuses "attractors" check-safety --attractors 0
refuses "seed" explore --seed -1 --out "$TMP/a"
refuses "seed" check-safety --seed 1.5
refuses "scene" check-safety --attractors 3 --scene kitchen
refuses "reactive-config" check-safety --attractors 3 --reactive-config "$TMP/none.json"
echo '{ "damping": ' >"$TMP/bad.json"
refuses "not valid JSON" check-safety --attractors 3 --reactive-config "$TMP/bad.json"
echo '{ "dampnig": 3 }' >"$TMP/key.json"
refuses "dampnig" check-safety --attractors 3 --reactive-config "$TMP/key.json"
echo '{ "field_barrier_m": 0 }' >"$TMP/barrier.json"
refuses "field_barrier_m" check-safety --attractors 3 --reactive-config "$TMP/barrier.json"
refuses "afile' is a file, not a directory" check-safety --attractors 3 --trace "$TMP/afile/t.csv"
refuses "directory" check-safety --attractors 3 --trace "$TMP"
refuses "trace-of" check-safety --attractors 3 --trace "$TMP/t.csv" --trace-of worst
refuses "beyond --attractors" check-safety --attractors 3 --trace "$TMP/t.csv" --trace-of 4
refuses "trace" check-safety --attractors 3 --trace-of 2
echo '{ "blocked_distance_deg": -1 }' >"$TMP/blocked.json"
refuses "blocked_distance_deg" check-safety --attractors 3 --reactive-config "$TMP/blocked.json"
[ -e "$TMP/t.csv" ] && { echo "FAIL: a refused --trace wrote its file"; failures=$((failures + 1)); }
mkdir -p "$TMP/robots/icub"
cp "$(dirname "$0")/../../robots/icub/robot.yaml" "$TMP/robots/icub/"
echo '<mujoco><worldbody>' >"$TMP/robots/icub/icub_upper_body.xml"
refuses "cannot load model" --robots "$TMP/robots" demo
refuses "robots" --robots "$TMP/nowhere" demo
refuses "run" render "$TMP/no-run"
refuses "report" report "$TMP/no-run"
refuses "ties" explore --ties lowest --out "$TMP/a"
refuses "schedule" explore --experiment table --schedule together --out "$TMP/a"
refuses "imperfection" explore --imperfection 11 --out "$TMP/a"
refuses "imperfection" explore --imperfection -1 --out "$TMP/a"
refuses "imperfection" explore --imperfection nan --out "$TMP/a"
refuses "ties" graph --ties lowest
refuses "seeds" graph --seeds 0
refuses "samples" graph --samples "$TMP/no-samples.txt"
printf '0.5 0.5\n0.5\n' >"$TMP/bad-samples.txt"
refuses "bad-samples.txt:2" graph --samples "$TMP/bad-samples.txt"
# Specs: each kind of mistake is one line naming the file and the key.
SPECS=$(dirname "$0")/../../experiments
sed 's/^seed: 1/sed: 1/' "$SPECS/icub-single-arm.yaml" >"$TMP/unknown-key.yaml"
refuses "unknown-key.yaml.*key 'sed': unknown key" explore --spec "$TMP/unknown-key.yaml" --out "$TMP/a"
sed 's/r_shoulder_roll/r_shoulder_rol/' "$SPECS/icub-single-arm.yaml" >"$TMP/bad-joint.yaml"
refuses "agents.right_arm.joints.1.*r_shoulder_rol" explore --spec "$TMP/bad-joint.yaml" --out "$TMP/a"
refuses "transitions.*whole number" explore --set transitions=lots --out "$TMP/a"
refuses "expected KEY=VALUE" explore --set transitions --out "$TMP/a"
refuses "excludes" explore --spec "$SPECS/icub-table.yaml" --experiment table --out "$TMP/a"
refuses "spec" explore --spec "$TMP/no-such-spec.yaml" --out "$TMP/a"
refuses "scene" demo --scene kitchen
refuses "run.sqlite" status "$TMP"
refuses "run.sqlite" export "$TMP" --out "$TMP/exported"
refuses "resume" explore --resume "$TMP/nowhere"
refuses "excludes" explore --resume "$TMP" --out "$TMP/a"
[ -e "$TMP/a" ] && { echo "FAIL: a refused run created its directory"; failures=$((failures + 1)); }

# A trailing slash names the same directory, and missing parents are made as mkdir -p does.
if "$CURIOUS" explore --transitions 2 --out "$TMP/made/for/slash/" --no-progress >"$TMP/out" \
  2>"$TMP/err" && [ -f "$TMP/made/for/slash/summary.json" ]; then
  echo "ok: --out DIR/ with a trailing slash, its parents made"
else
  echo "FAIL: --out DIR/ with a trailing slash and missing parents:"; cat "$TMP/err"
  failures=$((failures + 1))
fi
mv "$TMP/made/for/slash" "$TMP/slash"
# Times printed for people, while summary.json keeps its seconds at full precision.
TIMES='^explored 2 transitions in [0-9]+(\.[0-9])? (ms|s|min) \([0-9]+(\.[0-9])? (ms|s|min) of robot time\)$'
if grep -Eq "$TIMES" "$TMP/out" &&
  grep -Eq '"robot_seconds": [0-9]+\.[0-9]{4,}' "$TMP/slash/summary.json"; then
  echo "ok: $(head -1 "$TMP/out")"
else
  echo "FAIL: times not printed for people, or summary.json rounded:"; cat "$TMP/out"
  grep robot_seconds "$TMP/slash/summary.json"; failures=$((failures + 1))
fi
# A file of check-safety's in a directory that does not exist yet.
if "$CURIOUS" check-safety --attractors 1 --trace "$TMP/traces/of/one.csv" --trace-of 1 \
  >/dev/null 2>"$TMP/err" && [ -s "$TMP/traces/of/one.csv" ]; then
  echo "ok: --trace into missing directories"
else
  echo "FAIL: --trace into missing directories:"; cat "$TMP/err"; failures=$((failures + 1))
fi

# Numbers: every numeric option of these commands refuses a value that is not a number of
# its kind, or is out of its range, in the one form that names the option and the range.
refuses "^curious: --transitions: 99999999999 is out of range (1 to 10^9)$" \
  explore --transitions 99999999999 --out "$TMP/a"
refuses "^curious: --seed: -1 is out of range (0 to 9999999999999999999)$" \
  explore --seed -1 --out "$TMP/a"
refuses "^curious: --imperfection: 'nan' is not a number (0 to 10)$" \
  explore --imperfection nan --out "$TMP/a"
for option in "explore --transitions" "explore --seed" "explore --imperfection" \
  "explore --robot-seconds" "check-safety --attractors" "check-safety --seed" \
  "plan --trials" "plan --seed" "plan --off-plan-cost" "plan --tolerance" "plan --min-distance" \
  "compare-planners --trials" "compare-planners --seed" "compare-planners --min-distance" \
  "compare-planners --tolerance" "plan --rrt-time" "compare-planners --rrt-time"; do
  read -r command flag <<<"$option"
  case $command in
    explore) rest=(--out "$TMP/a") ;;
    plan) rest=(--model "$TMP/slash") ;;
    compare-planners) rest=(--model "$TMP/slash" --out "$TMP/c") ;;
    *) rest=() ;;
  esac
  refuses "^curious: $flag: 99999999999999999999 is out of range ([0-9.]* to [0-9.^]*)$" \
    "$command" "$flag" 99999999999999999999 "${rest[@]}"
  refuses "^curious: $flag: -1 is out of range (" "$command" "$flag" -1 "${rest[@]}"
  refuses "^curious: $flag: 'lots' is not a \(whole \)\?number (" \
    "$command" "$flag" lots "${rest[@]}"
  refuses "^curious: $flag: '1x' is not a \(whole \)\?number (" "$command" "$flag" 1x "${rest[@]}"
done
[ -e "$TMP/a" ] && { echo "FAIL: a refused number created a run"; failures=$((failures + 1)); }

# Planning on that run: the knob and the models are checked before anything moves.
refuses "off-plan-cost" plan --model "$TMP/slash" --off-plan-cost -1
refuses "off-plan-cost" plan --model "$TMP/slash" --off-plan-cost 101
refuses "off-plan-costs" compare-planners --model "$TMP/slash" --off-plan-costs 0.1,x --out "$TMP/c"
refuses "off-plan-costs" compare-planners --model "$TMP/slash" --off-plan-costs 0 --out "$TMP/c"
refuses "model" compare-planners --out "$TMP/c"
# Planners, beliefs and query distances, by name and before anything moves.
refuses "^curious: unknown planner 'astar' (known: direct, mdp, graph, prm, rrt-connect)$" \
  plan --model "$TMP/slash" --planner astar
refuses "unknown planner 'astar'" compare-planners --model "$TMP/slash" --planners direct,astar \
  --out "$TMP/c"
refuses "^curious: --planners: 'graph' given twice$" compare-planners --model "$TMP/slash" \
  --planners graph,graph --out "$TMP/c"
refuses "off-plan-costs apply to mdp" compare-planners --model "$TMP/slash" --planners graph \
  --off-plan-costs 1 --out "$TMP/c"
refuses "^curious: unknown belief 'hopeful' (known: observed, explorer)$" \
  plan --model "$TMP/slash" --belief hopeful
refuses "unknown belief 'hopeful'" compare-planners --model "$TMP/slash" --belief hopeful \
  --out "$TMP/c"
refuses "^curious: --min-distance 50: no visited start is that many actions from a visited goal" \
  plan --model "$TMP/slash" --min-distance 50
refuses "slash': --min-distance 50: no visited start" compare-planners --model "$TMP/slash" \
  --min-distance 50 --out "$TMP/c"
refuses "--target does not take --belief" plan --model "$TMP/slash" --target random \
  --belief explorer
refuses "not a run directory" compare-planners --model "$TMP/slash" --model "$TMP/nowhere" \
  --out "$TMP/c"
refuses "afile' is a file, not a directory" compare-planners --model "$TMP/slash" --out "$TMP/afile/c"
refuses "^curious: --record-trials: 2 is not a pair.s index (0..1)$" compare-planners \
  --model "$TMP/slash" --trials 2 --record-trials 2 --out "$TMP/c"
refuses "^curious: --record-trials: -1 is not a pair.s index (0..1)$" compare-planners \
  --model "$TMP/slash" --trials 2 --record-trials -1 --out "$TMP/c"
refuses "^curious: --record-trials: 0 given twice$" compare-planners --model "$TMP/slash" \
  --trials 2 --record-trials 0,0 --out "$TMP/c"
refuses "^curious: --record-trials: each must be a trial.s index (a whole number), not .x.$" \
  compare-planners --model "$TMP/slash" --record-trials x \
  --out "$TMP/c"
[ -e "$TMP/c" ] && { echo "FAIL: a refused comparison created its directory"; failures=$((failures + 1)); }

# RRTConnect is a planner of compare-planners like the others: by name, with its time limit.
if "$CURIOUS" compare-planners --model "$TMP/slash" --planners direct,rrt-connect --trials 2 \
  --rrt-time 2 --out "$TMP/rrt" >"$TMP/out" 2>"$TMP/err" &&
  grep -q '"planner": "rrt-connect"' "$TMP/rrt/planners.json" &&
  grep -q '"first": "rrt-connect"' "$TMP/rrt/planners.json"; then
  echo "ok: compare-planners --planners direct,rrt-connect"
else
  echo "FAIL: compare-planners --planners direct,rrt-connect:"; cat "$TMP/err"
  failures=$((failures + 1))
fi

# A recorded trial is a directory render replays: its world's spec and its motion, ending
# where planners.json says the trial's last step ended.
if "$CURIOUS" compare-planners --model "$TMP/slash" --planners direct,graph --trials 2 \
  --record-trials 1 --out "$TMP/rec" >"$TMP/out" 2>"$TMP/err" &&
  grep -qx "$TMP/rec/trials/model0-direct-static-trial1" "$TMP/out" &&
  grep -qx "$TMP/rec/trials/model0-graph-static-trial1" "$TMP/out" &&
  [ "$(ls "$TMP/rec/trials" | wc -l)" -eq 2 ] &&
  cmp -s "$TMP/slash/spec.yaml" "$TMP/rec/trials/model0-graph-static-trial1/spec.yaml" &&
  "$CURIOUS" render "$TMP/rec/trials/model0-direct-static-trial1" --views front --width 64 \
    --height 48 --out "$TMP/rec/fig" >>"$TMP/out" 2>>"$TMP/err" &&
  [ -s "$TMP/rec/fig/snapshot_front.png" ] &&
  /usr/bin/python3 - "$TMP/rec" <<'PY' 2>>"$TMP/err"
import csv, json, sys
root = sys.argv[1]
spec = open(root + "/trials/model0-direct-static-trial1/spec.yaml").read()
for record in json.load(open(root + "/planners.json"))["models"][0]["runs"]:
    trial = record["runs"][1]
    rows = list(csv.DictReader(open(f"{root}/trials/model0-{record['planner']}-static-trial1/poses.csv")))
    times = [float(r["robot_s"]) for r in rows]
    assert times == sorted(times) and len(rows) >= 2, record["planner"]
    # 10 samples a second over the trial's robot time, within a sample either way.
    assert abs(len(rows) - 10 * trial["robot_seconds"]) <= 2, (len(rows), trial["robot_seconds"])
    # What the directory's name says is in its trial.json too, for its readers.
    named = json.load(open(f"{root}/trials/model0-{record['planner']}-static-trial1/trial.json"))
    assert named == {"model": 0, "planner": record["planner"], "off_plan_cost": 0.0,
                     "scenario": "static", "pair": 1}, named
    last = trial["path"][-1]["deg"]
    joints = ["r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw", "r_elbow"]
    moved = [float(rows[-1][j]) for j in joints]
    assert max(abs(a - b) for a, b in zip(moved, last)) < 1.0, (moved, last)
PY
then
  echo "ok: compare-planners --record-trials: $(ls "$TMP/rec/trials" | tr '\n' ' ')"
else
  echo "FAIL: compare-planners --record-trials:"; cat "$TMP/out" "$TMP/err"
  failures=$((failures + 1))
fi

# A run with a parent agent (issue 31), short as the issue asks: plan --target-hand works
# on it, and its mistakes are one line each.
if "$CURIOUS" explore --experiment table-hierarchy --set hierarchy.start_after=30 \
    --transitions 90 --out "$TMP/parent" --no-progress >/dev/null 2>"$TMP/err" &&
  "$CURIOUS" plan --model "$TMP/parent" --target-hand random --trials 3 >"$TMP/hand.json" \
    2>"$TMP/err" &&
  /usr/bin/python3 - "$TMP/hand.json" <<'PY'
import json, math, sys
result = json.load(open(sys.argv[1]))
assert result["trials"] == 3 and 0 <= result["reached"] <= 3, result
assert result["parent_transitions"] == 60, result  # after 30 of 90, one per round
assert result["reached"] == sum(r["reached"] for r in result["runs"]), result
for r in result["runs"]:
    # reached is the final hand's distance within the tolerance, as measured.
    assert abs(math.dist(r["final_m"], r["target_m"]) - r["final_distance_m"]) < 1e-9, r
    assert r["reached"] == (r["final_distance_m"] <= result["tolerance_m"]), r
    assert r["reached"] or r["failure"] in ("no state reaches it", "step limit",
                                            "ended off target"), r
    assert r["goal_states"] > 0, r  # random targets are drawn where some state reaches them
    # The inverse-kinematics baseline beside it, judged by the same tolerance.
    assert r["direct_reached"] == (r["direct_final_distance_m"] <= result["tolerance_m"]), r
    assert r["ik_residual_m"] >= 0 and r["direct_robot_seconds"] > 0, r
    # And the children alone, each on its own model, within the same step limit.
    assert r["alone_reached"] == (r["alone_final_distance_m"] <= result["tolerance_m"]), r
    assert 0 <= r["alone_steps"] <= 30, r
assert result["direct_reached"] == sum(r["direct_reached"] for r in result["runs"]), result
assert result["alone_reached"] == sum(r["alone_reached"] for r in result["runs"]), result
PY
then
  echo "ok: plan --target-hand random on a short run with a parent"
else
  echo "FAIL: plan --target-hand:"; cat "$TMP/err"
  failures=$((failures + 1))
fi
# The flat baseline (one agent over the torso's and the arm's joints) meets the same
# targets through @FILE: one trial a target.
if "$CURIOUS" explore --experiment table-flat --transitions 60 --out "$TMP/flat" --no-progress \
    >/dev/null 2>"$TMP/err" &&
  "$CURIOUS" plan --model "$TMP/flat" --agent body --hand right_hand \
    --target-hand "@$TMP/hand.json" >"$TMP/flat.json" 2>"$TMP/err" &&
  /usr/bin/python3 - "$TMP/hand.json" "$TMP/flat.json" <<'PY'
import json, sys
parent, flat = (json.load(open(p)) for p in sys.argv[1:])
assert flat["planner"] == "flat" and parent["planner"] == "parent", (flat, parent)
assert [r["target_m"] for r in flat["runs"]] == [r["target_m"] for r in parent["runs"]]
assert flat["trials"] == 3 and flat["hand"] == parent["hand"] == "r_hand", flat
PY
then
  echo "ok: plan --target-hand @FILE on the flat baseline's run"
else
  echo "FAIL: plan --target-hand @FILE on a flat run:"; cat "$TMP/err"
  failures=$((failures + 1))
fi
refuses "^curious: --agent: the run in '.*flat' has no parent agent" \
  plan --model "$TMP/flat" --target-hand random
refuses "^curious: --hand: the model has no body 'nose'$" \
  plan --model "$TMP/flat" --agent body --hand nose --target-hand random
refuses "^curious: --agent: the run has a parent agent" \
  plan --model "$TMP/parent" --agent torso --target-hand random
refuses "^curious: --hand goes with --target-hand$" plan --model "$TMP/parent" --hand right_hand
echo '{"runs": []}' >"$TMP/empty.json"
refuses "holds no runs" plan --model "$TMP/parent" --target-hand "@$TMP/empty.json"
refuses "^curious: --target-hand must be 'random', @FILE or three numbers x,y,z in metres (got 2)$" \
  plan --model "$TMP/parent" --target-hand 0.1,0.2
refuses "^curious: --target-hand: 'up' is not a position in metres$" \
  plan --model "$TMP/parent" --target-hand 0.1,0.2,up
refuses "no parent agent" plan --model "$TMP/slash" --target-hand random
refuses "^curious: --tolerance-m goes with --target-hand$" plan --model "$TMP/parent" \
  --tolerance-m 0.1
refuses "^curious: --target-hand does not take --planner$" plan --model "$TMP/parent" \
  --target-hand random --planner graph
refuses "hierarchy.children" explore --experiment table-hierarchy --set \
  'hierarchy.children=[torso, head]' --out "$TMP/p2"

if [ "$failures" -ne 0 ]; then
  echo "$failures failed"; exit 1
fi
echo "all command-line checks passed"
