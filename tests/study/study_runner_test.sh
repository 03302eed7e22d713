#!/usr/bin/env bash
# The study runner end to end (docs/study-format.md):
#   - each bad study file gets one line on stderr, a non-zero exit, and nothing is written;
#   - every file of studies/ passes --dry-run with the expected number of runs;
#   - a tiny study (2 explorers x 2 seeds, 30 transitions, one plan step) runs with --jobs 2,
#     --status reports it, and a rerun redoes nothing;
#   - a study whose runs are check-safety (run:) writes each run's result, equal to
#     check-safety's own, and the table summed per experiment; a missing result is redone,
#     the others not; --only, --dry-run, --status and --slurm --wait know such runs;
#   - an after entry compares the planners on both runs' models at once; a rerun does not
#     repeat it; under --slurm --wait the runner runs it after the array; a failing one is
#     listed with its error;
#   - a study's oracle is built once by its own manifest line, equal to `curious oracle`'s,
#     each run's missing-information step equals `curious missing-information`'s, the
#     accuracy summary covers every explorer; a rerun redoes nothing, an oracle stopped midway
#     is completed to the same file; runs of another world than the oracle's are refused;
#   - a run that fails is listed with its one-line error and does not stop the others;
#   - a run stopped by SIGTERM is partial, not failed;
#   - a study killed midway (SIGKILL to the runner and every process under it) and run again
#     finishes without touching its finished run, and its resumed run equals an
#     uninterrupted one byte for byte.
#   bash study_runner_test.sh SOURCE_DIR PATH_TO_CURIOUS
set -euo pipefail
SOURCE=${1:?usage: study_runner_test.sh SOURCE_DIR PATH_TO_CURIOUS}
CURIOUS=${2:?usage: study_runner_test.sh SOURCE_DIR PATH_TO_CURIOUS}
TMP=$(mktemp -d "${TMPDIR:-/tmp}/study_runner_test.XXXXXX")
trap 'rm -rf "$TMP"' EXIT

fail() {
  echo "study_runner_test: $*" >&2
  exit 1
}

# --- bad study files: one line each, nothing written ---------------------------------------
expect_refused() {  # NAME EXPECTED_TEXT, the study in $TMP/NAME.yaml
  local name=$1 expected=$2 rc=0
  "$CURIOUS" study "$TMP/$name.yaml" --out "$TMP/out-$name" >"$TMP/stdout" 2>"$TMP/stderr" || rc=$?
  ((rc != 0)) || fail "$name: accepted"
  [[ $(wc -l <"$TMP/stderr") -eq 1 ]] || fail "$name: not one line: $(cat "$TMP/stderr")"
  [[ ! -s $TMP/stdout ]] || fail "$name: printed $(cat "$TMP/stdout")"
  grep -qF -- "$expected" "$TMP/stderr" || fail "$name: expected '$expected', got: $(cat "$TMP/stderr")"
  [[ ! -e $TMP/out-$name ]] || fail "$name: wrote $TMP/out-$name"
}
head='name: bad
experiment: single-arm'
printf '%s\nseeds: [1]\ncolour: red\n' "$head" >"$TMP/unknown.yaml"
expect_refused unknown "line 4: key 'colour': unknown key"
printf '%s\nseeds: [1]\naxes:\n  agents.right_arm.kk: [8, 16]\n' "$head" >"$TMP/axis.yaml"
expect_refused axis "line 5: key 'axes.agents.right_arm.kk': names no spec key"
printf '%s\nseeds: []\n' "$head" >"$TMP/seeds.yaml"
expect_refused seeds "line 3: key 'seeds': an empty seed list"
printf 'name: bad\nspec: no/such/spec.yaml\nseeds: [1]\n' >"$TMP/spec.yaml"
expect_refused spec "line 2: key 'spec': no spec file"
printf '%s\nseeds: [1]\naxes:\n  explorer: [curious, greedy]\n' "$head" >"$TMP/value.yaml"
expect_refused value "run 'greedy-seed1': spec '"

# --- every shipped study reads, with its number of runs ------------------------------------
declare -A expected_runs=([single-arm]=30 [humanoid]=30 [table]=20 [whole-arm]=3 [planners]=6
  [growth]=18 [k]=15 [tie-rules]=10 [imperfection]=15 [solver]=10 [safety-soak]=20 [safety-soak-humanoid]=5
  [where-a-plan-is-needed]=10 [growth-scenes]=30 [table-ablation]=40 [model-accuracy]=122)  # model-accuracy: 120 runs and 2 oracles
for file in "$SOURCE"/studies/*.yaml; do
  name=$(basename "$file" .yaml)
  [[ -n ${expected_runs[$name]:-} ]] || fail "studies/$name.yaml: no expected run count in this test"
  "$CURIOUS" study "$file" --out "$TMP/dry" --dry-run >"$TMP/manifest" ||
    fail "studies/$name.yaml: --dry-run failed"
  [[ $(wc -l <"$TMP/manifest") -eq ${expected_runs[$name]} ]] ||
    fail "studies/$name.yaml: $(wc -l <"$TMP/manifest") runs, expected ${expected_runs[$name]}"
  [[ ! -e $TMP/dry ]] || fail "--dry-run wrote $TMP/dry"
done

# --- a tiny study, its status, a rerun that does nothing -----------------------------------
cat >"$TMP/tiny.yaml" <<'EOF'
name: tiny
experiment: single-arm
seeds: 1-2
axes:
  explorer: [curious, random]
set:
  transitions: 30
steps:
  - plan: {trials: 1}
EOF
"$CURIOUS" study "$TMP/tiny.yaml" --out "$TMP/tiny" --jobs 2 >"$TMP/stdout" 2>"$TMP/stderr" ||
  fail "the tiny study failed: $(cat "$TMP/stdout" "$TMP/stderr")"
grep -q "study tiny: 4 finished, 0 running, 0 failed, of 4" "$TMP/stdout" || fail "no final tally"
[[ $(wc -l <"$TMP/tiny/manifest.txt") -eq 4 ]] || fail "manifest: not 4 lines"
[[ -f $TMP/tiny/study.yaml ]] || fail "no study.yaml in the study directory"
for run in curious-seed1 curious-seed2 random-seed1 random-seed2; do
  [[ -f $TMP/tiny/runs/$run/model.json && -s $TMP/tiny/runs/$run/plan.json ]] ||
    fail "$run: no model or plan"
  [[ -f $TMP/tiny/logs/$run.out && -f $TMP/tiny/logs/$run.err ]] || fail "$run: no logs"
done
grep -q '"explorer": "random"' "$TMP/tiny/runs/random-seed2/summary.json" || fail "random-seed2 is not random"
grep -q '"seed": 2' "$TMP/tiny/runs/random-seed2/summary.json" || fail "random-seed2 is not seed 2"
"$CURIOUS" study "$TMP/tiny" --status >"$TMP/status" || fail "--status failed"
[[ $(grep -c '  finished$' "$TMP/status") -eq 4 ]] || fail "--status: $(cat "$TMP/status")"
md5sum "$TMP"/tiny/runs/*/run.sqlite "$TMP"/tiny/runs/*/plan.json >"$TMP/before.md5"
"$CURIOUS" study "$TMP/tiny.yaml" --out "$TMP/tiny" --jobs 2 >/dev/null 2>&1 || fail "the rerun failed"
md5sum -c --quiet "$TMP/before.md5" || fail "the rerun changed a finished run"
grep -q "is explored; nothing to explore" "$TMP/tiny/logs/curious-seed1.out" || fail "the rerun explored"
# --only: one run of the grid.
"$CURIOUS" study "$TMP/tiny.yaml" --out "$TMP/tiny" --only 'random-*' --dry-run >"$TMP/only"
[[ $(wc -l <"$TMP/only") -eq 2 ]] || fail "--only random-*: $(cat "$TMP/only")"

# --- --slurm: the job array as sbatch would run it (a stand-in; tests/study/slurm_* run a
# real cluster) gives the same runs ---------------------------------------------------------
cat >"$TMP/fake-sbatch" <<'EOF'
#!/usr/bin/env bash
# sbatch --parsable [--wait] FILE: every task of FILE's --array, one after another.
set -euo pipefail
file=${*: -1}
n=$(sed -n 's/^#SBATCH --array=1-\([0-9]*\)$/\1/p' "$file")
echo "$*" >"$(dirname "$file")/sbatch-args"
for ((i = 1; i <= n; i++)); do SLURM_ARRAY_TASK_ID=$i bash "$file"; done
echo "4242"
EOF
chmod +x "$TMP/fake-sbatch"
CURIOUS_SBATCH=$TMP/fake-sbatch "$CURIOUS" study "$TMP/tiny.yaml" --out "$TMP/slurm" --slurm --wait \
  >"$TMP/stdout" 2>&1 || fail "--slurm --wait failed: $(cat "$TMP/stdout")"
grep -q -- "--parsable --wait $TMP/slurm/study.sbatch" "$TMP/slurm/sbatch-args" || fail "sbatch's arguments"
grep -q "#SBATCH --output=$TMP/slurm/logs/slurm-%A_%a.out" "$TMP/slurm/study.sbatch" || fail "no --output"
for run in curious-seed1 random-seed2; do
  cmp -s "$TMP/slurm/runs/$run/model.json" "$TMP/tiny/runs/$run/model.json" ||
    fail "$run differs under --slurm"
done
CURIOUS_SBATCH=$TMP/fake-sbatch "$CURIOUS" study "$TMP/tiny.yaml" --out "$TMP/slurm" --slurm \
  >"$TMP/stdout" 2>&1 || fail "--slurm failed: $(cat "$TMP/stdout")"
grep -q "submitted job 4242 (4 tasks); watch it with: curious study $TMP/slurm --status" \
  "$TMP/stdout" || fail "--slurm without --wait: $(cat "$TMP/stdout")"

# --- runs that are a command (run: check-safety), and their table --------------------------
# The stats script reads runs through the built package (scripts/curious_import.py).
export PYTHONPATH
PYTHONPATH=$(dirname "$CURIOUS")/python${PYTHONPATH:+:$PYTHONPATH}
cat >"$TMP/soak.yaml" <<'EOF'
name: soak
seeds: [11, 12]
axes:
  experiment: [single-arm, table]
run:
  check-safety: {attractors: 20}
stats:
  - name: safety
    script: safety_table.py
    args: [--json, "{stats}/safety.json", --markdown, "{stats}/safety.md", "{run_dirs}"]
EOF
"$CURIOUS" study "$TMP/soak.yaml" --out "$TMP/soak" --only 'table-*' --dry-run >"$TMP/only"
[[ $(wc -l <"$TMP/only") -eq 2 && ! -e $TMP/soak ]] || fail "soak --only --dry-run: $(cat "$TMP/only")"
"$CURIOUS" study "$TMP/soak.yaml" --out "$TMP/soak" --only 'table-*' --jobs 2 >"$TMP/stdout" 2>&1 ||
  fail "the soak's table runs failed: $(cat "$TMP/stdout")"
grep -q "stats: not yet, 2 runs of the study are not finished" "$TMP/stdout" || fail "soak stats ran early"
"$CURIOUS" study "$TMP/soak" --status >"$TMP/status" || fail "soak --status failed"
grep -q '^table-seed12  finished$' "$TMP/status" && grep -q '^single-arm-seed11  not started$' \
  "$TMP/status" || fail "soak --status: $(cat "$TMP/status")"
"$CURIOUS" study "$TMP/soak.yaml" --out "$TMP/soak" --jobs 2 >"$TMP/stdout" 2>&1 ||
  fail "the soak failed: $(cat "$TMP/stdout")"
grep -q "study soak: 4 finished, 0 running, 0 failed, of 4" "$TMP/stdout" || fail "soak tally"
for run in single-arm-seed11 single-arm-seed12 table-seed11 table-seed12; do
  [[ -s $TMP/soak/runs/$run/check-safety.json && ! -e $TMP/soak/runs/$run/run.sqlite ]] ||
    fail "$run: no check-safety result, or it explored"
done
"$CURIOUS" check-safety --scene table --seed 12 --attractors 20 >"$TMP/direct.json"
cmp -s <(grep -v wall_seconds "$TMP/direct.json") \
  <(grep -v wall_seconds "$TMP/soak/runs/table-seed12/check-safety.json") ||
  fail "the study's check-safety differs from check-safety --scene table --seed 12"
grep -q '^| table | 2 | 40 | ' "$TMP/soak/stats/safety.md" || fail "soak table: $(cat "$TMP/soak/stats/safety.md")"
grep -q '"group": "single-arm"' "$TMP/soak/stats/safety.json" || fail "soak JSON"
md5sum "$TMP"/soak/runs/*/check-safety.json >"$TMP/soak.md5"
rm "$TMP/soak/runs/single-arm-seed12/check-safety.json"
"$CURIOUS" study "$TMP/soak.yaml" --out "$TMP/soak" --jobs 2 >/dev/null 2>&1 || fail "the soak's rerun failed"
"$CURIOUS" check-safety --scene alone --seed 12 --attractors 20 >"$TMP/direct.json"
cmp -s <(grep -v wall_seconds "$TMP/direct.json") \
  <(grep -v wall_seconds "$TMP/soak/runs/single-arm-seed12/check-safety.json") ||
  fail "the redone check differs from check-safety --scene alone --seed 12"
grep -v single-arm-seed12 "$TMP/soak.md5" | md5sum -c --quiet || fail "the soak's rerun redid a finished check"
grep -q "has its check-safety output; nothing to do" "$TMP/soak/logs/table-seed11.out" ||
  fail "the rerun redid a finished check"
CURIOUS_SBATCH=$TMP/fake-sbatch "$CURIOUS" study "$TMP/soak.yaml" --out "$TMP/soak-slurm" --slurm \
  --wait >"$TMP/stdout" 2>&1 || fail "the soak under --slurm --wait: $(cat "$TMP/stdout")"
cmp -s <(grep -v wall "$TMP/soak/stats/safety.json") <(grep -v wall "$TMP/soak-slurm/stats/safety.json") ||
  fail "the soak's table differs under --slurm"

# --- after: the planners compared on every model of a group at once -------------------------
cat >"$TMP/pooled.yaml" <<'EOF'
name: pooled
seeds: [1, 2]
axes:
  experiment: [single-arm]
set:
  explorer: curious
  transitions: 30
after:
  - name: planners
    group_by: [experiment]
    compare-planners: {trials: 2, seed: 1, off-plan-costs: "0.3,1"}
EOF
"$CURIOUS" study "$TMP/pooled.yaml" --out "$TMP/pooled" --jobs 2 >"$TMP/stdout" 2>&1 ||
  fail "the pooled study failed: $(cat "$TMP/stdout")"
grep -qF -- "'--model' '$TMP/pooled/runs/single-arm-seed1' '--model' '$TMP/pooled/runs/single-arm-seed2'" \
  "$TMP/stdout" || fail "after: not one command over both models: $(cat "$TMP/stdout")"
for file in planners.md planners.json planners.png; do
  [[ -s $TMP/pooled/after/planners-single-arm/$file ]] || fail "after: no $file"
done
[[ -s $TMP/pooled/after/planners-single-arm.out ]] || fail "after: no output"
[[ $(grep -c '"run_dir"' "$TMP/pooled/after/planners-single-arm/planners.json") -eq 2 ]] ||
  fail "after: not both models"
"$CURIOUS" study "$TMP/pooled" --status >"$TMP/status" || fail "pooled --status failed"
grep -q '^after planners-single-arm  done$' "$TMP/status" || fail "pooled --status: $(cat "$TMP/status")"
md5sum "$TMP/pooled/after/planners-single-arm/planners.json" >"$TMP/pooled.md5"
# Wall times aside (plan_wall_ms, build times), a comparison made again is the same.
untimed() { grep -Ev '_ms"|wall|seconds_to_build' "$1"; }
untimed "$TMP/pooled/after/planners-single-arm/planners.json" >"$TMP/pooled.json"
"$CURIOUS" study "$TMP/pooled.yaml" --out "$TMP/pooled" --jobs 2 >"$TMP/stdout" 2>&1 || fail "pooled rerun"
grep -q "^after " "$TMP/stdout" && fail "the rerun ran the after entry again: $(cat "$TMP/stdout")"
md5sum -c --quiet "$TMP/pooled.md5" || fail "the rerun changed the comparison"
# Under --slurm --wait the runner runs it once the array has returned.
rm -r "$TMP/pooled/after"
CURIOUS_SBATCH=$TMP/fake-sbatch "$CURIOUS" study "$TMP/pooled.yaml" --out "$TMP/pooled" --slurm --wait \
  >"$TMP/stdout" 2>&1 || fail "pooled --slurm --wait: $(cat "$TMP/stdout")"
cmp -s "$TMP/pooled.json" <(untimed "$TMP/pooled/after/planners-single-arm/planners.json") ||
  fail "the comparison under --slurm differs"
# A failing one: listed with its error, the exit 1.
sed 's/seed: 1, off/agent: nobody, seed: 1, off/; s/name: planners/name: broken/' "$TMP/pooled.yaml" \
  >"$TMP/broken-after.yaml"
rc=0
"$CURIOUS" study "$TMP/broken-after.yaml" --out "$TMP/pooled" --jobs 2 >"$TMP/stdout" 2>&1 || rc=$?
((rc == 1)) || fail "a failed after entry: exit $rc"
grep -q "^after broken-single-arm: failed (exit [0-9]*): .*nobody" "$TMP/stdout" ||
  fail "the failed after entry: $(cat "$TMP/stdout")"
rc=0
"$CURIOUS" study "$TMP/pooled" --status >"$TMP/status" || rc=$?
((rc == 1)) && grep -q "^after broken-single-arm  failed: .*nobody" "$TMP/status" ||
  fail "--status of a failed after entry: $(cat "$TMP/status")"
[[ ! -e $TMP/pooled/after/broken-single-arm.out ]] || fail "a failed after entry left its output"

# --- an oracle, each run's missing information against it, and the accuracy summary ---------
# A small world (the shoulder pitch and elbow: 9 states, k 4), as tests/experiments/oracle_test.sh.
cat >"$TMP/acc.yaml" <<'EOF'
name: acc
experiment: single-arm
seeds: 1-2
axes:
  explorer: [curious, random]
set:
  transitions: 30
  agents.right_arm.joints: [r_shoulder_pitch, r_elbow]
  agents.right_arm.k: 4
oracle:
  repeats: 2
  seed: 3
  reference-transitions: 40
  set:
    agents.right_arm.joints: [r_shoulder_pitch, r_elbow]
    agents.right_arm.k: 4
steps:
  - missing-information: {every: 5}
after:
  - accuracy: {levels: "0.9,0.5"}
EOF
"$CURIOUS" study "$TMP/acc.yaml" --out "$TMP/acc" --dry-run >"$TMP/manifest" || fail "acc --dry-run"
[[ $(wc -l <"$TMP/manifest") -eq 5 ]] && head -1 "$TMP/manifest" | grep -q "study-run '$TMP/acc' 'oracle' " ||
  fail "acc: the oracle is not the manifest's first line: $(cat "$TMP/manifest")"
"$CURIOUS" study "$TMP/acc.yaml" --out "$TMP/acc" --jobs 2 >"$TMP/stdout" 2>&1 ||
  fail "the accuracy study failed: $(cat "$TMP/stdout")"
grep -q "study acc: 4 finished, 0 running, 0 failed, of 4" "$TMP/stdout" || fail "acc tally: $(cat "$TMP/stdout")"
SMALL=(--experiment single-arm --set "agents.right_arm.joints=[r_shoulder_pitch, r_elbow]"
  --set agents.right_arm.k=4)
"$CURIOUS" oracle "${SMALL[@]}" --repeats 2 --seed 3 --reference-transitions 40 \
  --out "$TMP/acc-oracle" >/dev/null 2>&1 || fail "curious oracle"
cmp -s "$TMP/acc/oracles/oracle/oracle.json" "$TMP/acc-oracle/oracle.json" ||
  fail "the study's oracle differs from curious oracle's"
for run in curious-seed1 curious-seed2 random-seed1 random-seed2; do
  "$CURIOUS" missing-information "$TMP/acc/runs/$run" --oracle "$TMP/acc-oracle" --every 5 \
    >"$TMP/mi.csv" 2>/dev/null || fail "$run: curious missing-information"
  cmp -s "$TMP/mi.csv" "$TMP/acc/runs/$run/missing-information.csv" ||
    fail "$run: the step's missing information differs from curious missing-information's"
done
for file in accuracy.json accuracy.md missing_information.png missing_information_robot_time.png; do
  [[ -s $TMP/acc/after/accuracy/$file ]] || fail "accuracy: no $file"
done
/usr/bin/python3 - "$TMP/acc/after/accuracy/accuracy.json" "$TMP/acc/runs" <<'PYEOF' || fail "accuracy.json"
import json, sys
result = json.load(open(sys.argv[1]))
assert result["levels"] == [0.9, 0.5], result["levels"]
groups = result["panels"]["all runs"]
assert sorted(groups) == ["curious", "random"], sorted(groups)
for explorer, g in groups.items():
    assert g["seeds"] == [1, 2], g["seeds"]
    # The initial missing information is the first row's total, the same for every run.
    first = [float(open(f"{sys.argv[2]}/{explorer}-seed{s}/missing-information.csv").readlines()[1]
                   .split(",")[1]) for s in (1, 2)]
    assert abs(g["initial"] - sum(first) / 2) < 1e-9, (g["initial"], first)
    assert g["final_total"]["median"] < g["initial"], g
    assert g["by_transitions"]["x"][0] == 0 and g["by_transitions"]["x"][-1] == 30
    assert [lv["share"] for lv in g["levels"]] == [0.9, 0.5]
PYEOF
"$CURIOUS" study "$TMP/acc" --status >"$TMP/status" || fail "acc --status failed"
grep -q '^oracle  done$' "$TMP/status" && grep -q '^after accuracy  done$' "$TMP/status" ||
  fail "acc --status: $(cat "$TMP/status")"
md5sum "$TMP"/acc/oracles/oracle/oracle.json "$TMP"/acc/runs/*/missing-information.csv >"$TMP/acc.md5"
"$CURIOUS" study "$TMP/acc.yaml" --out "$TMP/acc" --jobs 2 >"$TMP/stdout" 2>&1 || fail "acc rerun"
md5sum -c --quiet "$TMP/acc.md5" || fail "the rerun changed the oracle or a run's missing information"
grep -q "oracle 'oracle' is built; nothing to do" "$TMP/acc/logs/oracle.out" || fail "the rerun rebuilt the oracle"
# An oracle stopped midway (its merge and two states not yet written) is completed, to the
# same file, by the study run again.
rm "$TMP/acc/oracles/oracle/oracle.json" "$TMP"/acc/oracles/oracle/states/state-000[45].json
"$CURIOUS" study "$TMP/acc" --status >"$TMP/status" || true
grep -q '^oracle  partial (7 states done)$' "$TMP/status" || fail "a stopped oracle: $(cat "$TMP/status")"
"$CURIOUS" study "$TMP/acc.yaml" --out "$TMP/acc" --jobs 2 >"$TMP/stdout" 2>&1 || fail "acc resumed"
md5sum -c --quiet "$TMP/acc.md5" || fail "the completed oracle differs from the uninterrupted one"
grep -q "2 states tried now, 9 of 9 done" "$TMP/acc/logs/oracle.out" || fail "the oracle was not resumed"
# Runs of another world than their oracle's are refused before anything runs.
sed 's/  explorer: \[curious, random\]/  imperfection: [1, 3]/' "$TMP/acc.yaml" >"$TMP/worlds.yaml"
expect_refused worlds "run 'imperfection_3-seed1' is not of the world of oracle 'oracle': imperfection"

# --- a failed run is listed with its error; the others go on -------------------------------
mkdir -p "$TMP/broken/runs/curious-seed1"
echo "not a database" >"$TMP/broken/runs/curious-seed1/run.sqlite"
rc=0
"$CURIOUS" study "$TMP/tiny.yaml" --out "$TMP/broken" --jobs 2 >"$TMP/stdout" 2>&1 || rc=$?
((rc != 0)) || fail "a study with a failed run exited 0"
grep -q "^curious-seed1  failed: .*run.sqlite.* is not a SQLite database" "$TMP/stdout" ||
  fail "the failed run's error: $(cat "$TMP/stdout")"
[[ $(grep -c '  finished$' "$TMP/stdout") -eq 3 ]] || fail "the others did not finish: $(cat "$TMP/stdout")"
rc=0
"$CURIOUS" study "$TMP/broken" --status >/dev/null || rc=$?
((rc != 0)) || fail "--status of a failed study exited 0"

# --- a spec given relative to the study file, the study run from elsewhere; a run that
# cannot start (its spec gone) leaves its exit code and error, so it shows as failed --------
mkdir -p "$TMP/rel/studies" "$TMP/rel/experiments" "$TMP/elsewhere"
cp "$SOURCE/experiments/icub-single-arm.yaml" "$TMP/rel/experiments/arm.yaml"
printf 'name: rel\nspec: ../experiments/arm.yaml\nseeds: [1]\nset:\n  transitions: 20\n' \
  >"$TMP/rel/studies/rel.yaml"
(cd "$TMP/rel" && "$CURIOUS" study studies/rel.yaml --out ../elsewhere/rel --jobs 1) \
  >"$TMP/stdout" 2>&1 || fail "a relative spec path: $(cat "$TMP/stdout")"
grep -q "^spec: $TMP/rel/experiments/arm.yaml$" "$TMP/elsewhere/rel/study.yaml" ||
  fail "the study directory's copy does not name the spec absolutely: $(cat "$TMP/elsewhere/rel/study.yaml")"
rm -r "$TMP/elsewhere/rel/runs/seed1"
mv "$TMP/rel/experiments/arm.yaml" "$TMP/rel/experiments/gone.yaml"
(cd "$TMP/elsewhere" && "$CURIOUS" study-run rel seed1) >/dev/null 2>"$TMP/stderr" && fail "a run without its spec ran"
grep -q "no spec file '$TMP/rel/experiments/arm.yaml'" "$TMP/stderr" || fail "study-run's error: $(cat "$TMP/stderr")"
[[ $(cat "$TMP/elsewhere/rel/logs/seed1.exit") == 1 ]] || fail "a run that could not start left no exit code"
"$CURIOUS" study "$TMP/elsewhere/rel" --status >/dev/null 2>"$TMP/stderr" && fail "--status: the spec is gone"
[[ $(wc -l <"$TMP/stderr") -eq 1 ]] && grep -q "no spec file" "$TMP/stderr" || fail "--status: $(cat "$TMP/stderr")"
rc=0
"$CURIOUS" study-run "$TMP/elsewhere/rel" ../escape >"$TMP/stdout" 2>&1 || rc=$?
((rc != 0)) && grep -q "'../escape' is no run name" "$TMP/stdout" || fail "study-run accepted '../escape'"
[[ ! -e $TMP/elsewhere/escape.lock ]] || fail "study-run wrote outside the study directory"

# --- killed midway, run again ----------------------------------------------------------------
cat >"$TMP/kill.yaml" <<'EOF'
name: kill
experiment: single-arm
seeds: [3, 4]
set:
  explorer: random
  transitions: 150
EOF
descendants() {
  local child
  for child in $(ps -o pid= --ppid "$1"); do
    echo "$child"
    descendants "$child"
  done
}
setsid "$CURIOUS" study "$TMP/kill.yaml" --out "$TMP/kill" --jobs 1 >"$TMP/kill.log" 2>&1 &
runner=$!
killed=0
for _ in $(seq 1 600); do
  if "$CURIOUS" study "$TMP/kill" --status >"$TMP/status" 2>/dev/null &&
    grep -q '^seed3  finished$' "$TMP/status" &&
    grep -Eq '^seed4  running \(([2-9][0-9]|1[0-4][0-9]) transitions so far\)$' "$TMP/status"; then
    # Stopped first, so that nothing starts another process in between.
    processes="$runner $(descendants "$runner")"
    # shellcheck disable=SC2086
    kill -STOP $processes
    # shellcheck disable=SC2086
    kill -KILL $processes
    killed=1
    break
  fi
  sleep 0.1
done
wait "$runner" 2>/dev/null || true
((killed)) || fail "the study was not caught midway: $(cat "$TMP/status" "$TMP/kill.log")"
"$CURIOUS" study "$TMP/kill" --status >"$TMP/status" || true
grep -Eq '^seed4  partial \([0-9]+ transitions so far\)$' "$TMP/status" ||
  fail "after the kill: $(cat "$TMP/status")"
md5sum "$TMP/kill/runs/seed3/run.sqlite" >"$TMP/finished.md5"
"$CURIOUS" study "$TMP/kill.yaml" --out "$TMP/kill" --jobs 1 >"$TMP/stdout" 2>&1 ||
  fail "the study run again failed: $(cat "$TMP/stdout")"
md5sum -c --quiet "$TMP/finished.md5" || fail "the finished run was redone"
grep -q -- "--resume" "$TMP/kill/logs/seed4.out" || fail "seed4 was not resumed"
"$CURIOUS" explore --experiment single-arm --set explorer.kind=random --set transitions=150 \
  --set seed=4 --out "$TMP/uninterrupted" --no-progress >/dev/null
for file in model.json transitions.csv; do
  cmp -s "$TMP/kill/runs/seed4/$file" "$TMP/uninterrupted/$file" ||
    fail "the resumed run's $file differs from an uninterrupted run's"
done
# --- a run stopped by SIGTERM (as at Slurm's time limit) is partial, not failed --------------
"$CURIOUS" study "$TMP/kill.yaml" --out "$TMP/stopped" --only seed3 --jobs 1 >"$TMP/stopped.log" 2>&1 &
runner=$!
stopped=0
for _ in $(seq 1 600); do
  if "$CURIOUS" study "$TMP/stopped" --status >"$TMP/status" 2>/dev/null &&
    grep -Eq '^seed3  running \(([1-9][0-9]|1[0-4][0-9]) transitions so far\)$' "$TMP/status"; then
    for process in $(descendants "$runner"); do
      if tr '\0' ' ' <"/proc/$process/cmdline" 2>/dev/null | grep -q ' explore '; then
        kill -TERM "$process"
        stopped=1
      fi
    done
    break
  fi
  sleep 0.1
done
rc=0
wait "$runner" || rc=$?
((stopped)) || fail "the exploration was not caught running: $(cat "$TMP/status" "$TMP/stopped.log")"
((rc != 0)) || fail "a study with a stopped run exited 0"
"$CURIOUS" study "$TMP/stopped" --status >"$TMP/status" || fail "--status: a stopped run counts as failed"
grep -Eq '^seed3  partial \([0-9]+ transitions so far\)$' "$TMP/status" ||
  fail "the stopped run: $(cat "$TMP/status")"

echo "study_runner_test: ok"
