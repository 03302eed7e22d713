#!/usr/bin/env bash
# Runs that survive SIGKILL (issue 11): single-arm (300 transitions), table (60 per
# agent), single-arm with the incremental solver (200), single-arm growing its state
# space (300), the moving box (200: the box's motion is in the checkpoint, issue 13),
# single-arm with issue 29's pig and count-bonus explorers (200 each) and a mixed table run
# (curious torso, random arms, 100 per agent; issue 30) and a table run with a parent agent
# (80 per agent; issue 31) are each killed with SIGKILL at random moments (4, 4, 3, 3, 3, 3,
# 3, 3 and 3) and resumed with
# `explore --resume DIR` each time; no committed transition may be lost, and the resumed
# run must equal the uninterrupted one byte for byte (transitions*.csv, rewards*.csv,
# model*.json, and the database's transitions and trajectory rows). The kill moments come from
# a fixed seed, printed; KILL_SEED=N reproduces another draw.
#   bash kill_test.sh SOURCE_DIR PATH_TO_CURIOUS
set -u
SOURCE=${1:?usage: kill_test.sh SOURCE_DIR PATH_TO_CURIOUS}
CURIOUS=${2:?usage: kill_test.sh SOURCE_DIR PATH_TO_CURIOUS}
SEED=${KILL_SEED:-20261215}
TMP=$(mktemp -d "${TMPDIR:-/tmp}/kill_test.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
# One binary for the whole test, even if the build tree is rebuilt meanwhile.
cp "$CURIOUS" "$TMP/curious"
echo "kill-time seed $SEED (KILL_SEED=$SEED bash $0 $SOURCE $CURIOUS reproduces it)"
failures=0
/usr/bin/python3 "$SOURCE/tests/experiments/kill_resume.py" "$TMP/curious" "$TMP" \
  --kills 4 --seed "$SEED" --label single-arm -- --transitions 300 --seed 4 ||
  failures=$((failures + 1))
/usr/bin/python3 "$SOURCE/tests/experiments/kill_resume.py" "$TMP/curious" "$TMP" \
  --kills 4 --seed "$((SEED + 1))" --label table -- --experiment table --transitions 60 --seed 4 ||
  failures=$((failures + 1))
# The incremental solver's values come back by replay; the checkpoint's digest checks it.
/usr/bin/python3 "$SOURCE/tests/experiments/kill_resume.py" "$TMP/curious" "$TMP" \
  --kills 3 --seed "$((SEED + 2))" --label incremental -- --transitions 200 --seed 5 \
  --solver incremental --k 2n ||
  failures=$((failures + 1))
# Growth (issue 16): seed 7 adds states at transitions 92, 151 and 281; the replay grows
# them again and the checkpoint's grown space checks it.
/usr/bin/python3 "$SOURCE/tests/experiments/kill_resume.py" "$TMP/curious" "$TMP" \
  --kills 3 --seed "$((SEED + 3))" --label grow -- --transitions 300 --seed 7 --grow ||
  failures=$((failures + 1))
/usr/bin/python3 "$SOURCE/tests/experiments/kill_resume.py" "$TMP/curious" "$TMP" \
  --kills 3 --seed "$((SEED + 4))" --label moving-box -- --experiment moving-box \
  --transitions 200 --seed 6 ||
  failures=$((failures + 1))
# Issue 29's explorers: what they derive from the model (PIG and its values, the bonuses
# and theirs) comes back by replay; the checkpoint holds pig's generator.
/usr/bin/python3 "$SOURCE/tests/experiments/kill_resume.py" "$TMP/curious" "$TMP" \
  --kills 3 --seed "$((SEED + 5))" --label pig -- --explorer pig --transitions 200 --seed 8 ||
  failures=$((failures + 1))
/usr/bin/python3 "$SOURCE/tests/experiments/kill_resume.py" "$TMP/curious" "$TMP" \
  --kills 3 --seed "$((SEED + 6))" --label count-bonus -- --explorer count-bonus \
  --transitions 200 --seed 9 ||
  failures=$((failures + 1))
# A mixed run (issue 30): a curious torso with random arms; each agent's explorer is made
# again from the stored spec at every resume, and each generator comes back from the checkpoint.
/usr/bin/python3 "$SOURCE/tests/experiments/kill_resume.py" "$TMP/curious" "$TMP" \
  --kills 3 --seed "$((SEED + 7))" --label mixed -- --experiment table --transitions 100 \
  --seed 10 --set agents.left_arm.explorer.kind=random --set agents.right_arm.explorer.kind=random ||
  failures=$((failures + 1))
# A parent agent (issue 31) over the torso and the right arm, from the children's 20th
# transition: its rows move a child between two of the child's own, so the replay runs in
# commit order; its generator and whose turn is next come back from the checkpoint, and the
# interesting sets the replay chooses again are checked against the checkpoint's.
/usr/bin/python3 "$SOURCE/tests/experiments/kill_resume.py" "$TMP/curious" "$TMP" \
  --kills 3 --seed "$((SEED + 8))" --label hierarchy -- --experiment table-hierarchy \
  --transitions 80 --seed 11 --set hierarchy.start_after=20 ||
  failures=$((failures + 1))
if [ "$failures" -ne 0 ]; then
  echo "kill_test: $failures of 9 experiments failed (kill-time seed $SEED)"
  exit 1
fi
echo "kill_test: ok"
