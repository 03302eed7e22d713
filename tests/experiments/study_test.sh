#!/usr/bin/env bash
# Test of the study scripts (scripts/single_arm_study.sh, table_study.sh, study_lib.sh,
# study_run.sh, study_stats.py).
#   bash tests/experiments/study_test.sh SOURCE_DIR CURIOUS_BIN
# Most checks drive the scripts with a fake `curious` (it writes a summary.json from its
# arguments in no time); the statistics are checked on summaries with known numbers; and
# one tiny real study of each experiment checks that CURIOUS_BIN takes the flags the
# scripts pass and that its summaries feed the statistics.
set -u

SRC=${1:?usage: study_test.sh SOURCE_DIR CURIOUS_BIN}
REAL=${2:?usage: study_test.sh SOURCE_DIR CURIOUS_BIN}
PY=/usr/bin/python3  # Debian's interpreter, the one with numpy
SINGLE="$SRC/scripts/single_arm_study.sh"
TABLE="$SRC/scripts/table_study.sh"
STATS="$SRC/scripts/study_stats.py"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/study_test.XXXXXX")
trap 'rm -rf "$TMP"' EXIT

failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
pass() { echo "ok: $*"; }

# ---------------------------------------------------------------- a fake curious
# explore: writes OUT/summary.json from its flags, honours --overwrite by clearing OUT,
# logs "explore OUT" to $FAKE_CALLS, and fails for seed $FAKE_FAIL_SEED.
# report: logs "report ARGS" and makes the --out directory.
FAKE="$TMP/fake"
mkdir -p "$FAKE"
cat >"$FAKE/curious" <<'EOF'
#!/usr/bin/python3
import json, os, shutil, sys
cmd, args = sys.argv[1], sys.argv[2:]
def opt(name, default=None):
    return args[args.index(name) + 1] if name in args else default
with open(os.environ["FAKE_CALLS"], "a") as log:
    log.write(f"{cmd} {opt('--out') if cmd == 'explore' else ' '.join(args)}\n")
out = opt("--out")
if cmd == "report":
    os.makedirs(out, exist_ok=True)
    sys.exit(0)
if cmd == "compare-planners":
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "planners.md"), "w") as f:
        f.write("| mdp | fake |\n")
    sys.exit(0)
if os.environ.get("FAKE_FAIL_SEED") == opt("--seed"):
    sys.exit(1)
if os.path.isdir(out) and "--overwrite" in args:
    shutil.rmtree(out)
os.makedirs(out)
seed, n = int(opt("--seed")), int(opt("--transitions"))
s = {"experiment": opt("--experiment"), "explorer": opt("--explorer"), "seed": seed,
     "tie_rule": opt("--ties", "random"), "schedule": opt("--schedule", "lockstep"),
     "imperfection": float(opt("--imperfection", "1")), "interrupted": False,
     "until_covered": "--until-covered" in args, "wall_seconds": 1.5, "robot_seconds": 10.0}
graph = {"in_degree_min": 3, "in_degree_median": 8, "in_degree_max": 12, "without_reverse": 2}
if s["experiment"] == "single-arm":
    s.update(transitions=n, first_full_coverage=100 * seed, graph=graph)
else:
    s["transitions"] = 3 * n
    s["agents"] = {a: {"transitions": n, "first_full_coverage": None, "graph": graph,
                       "near_table": seed} for a in ("torso", "left_arm", "right_arm")}
    del s["agents"]["torso"]["near_table"]
with open(os.path.join(out, "summary.json"), "w") as f:
    json.dump(s, f)
EOF
chmod +x "$FAKE/curious"
export FAKE_CALLS="$TMP/calls.log"
: >"$FAKE_CALLS"

# explore_calls: the run directories the fake explored since the last call, sorted.
explore_calls() {
  grep '^explore ' "$FAKE_CALLS" | sed 's/^explore //' | sort
  : >"$FAKE_CALLS"
}

# run_dirs MANIFEST: the --out directory of every line.
run_dirs() { grep -o -- '--out [^ ]*' "$1" | sed 's/^--out //'; }

# ---------------------------------------------------------------- bad arguments
# usage_error NAME SCRIPT ARGS...: exit 2, nothing on stdout, one stderr line naming the
# script, and no output directory made.
usage_error() {
  local name=$1 script=$2; shift 2
  local prog
  prog=$(basename "$script" .sh)
  rm -rf "$TMP/bad-out"
  bash "$script" "$@" >"$TMP/out" 2>"$TMP/err"
  local rc=$? lines
  lines=$(wc -l <"$TMP/err")
  if ((rc != 2)); then
    fail "$name: exit $rc, expected 2 (stderr: $(head -c 500 "$TMP/err"))"
  elif ((lines != 1)) || ! grep -q "^$prog: " "$TMP/err"; then
    fail "$name: stderr is not one '$prog: ' line: $(head -c 500 "$TMP/err")"
  elif [[ -s "$TMP/out" || -e "$TMP/bad-out" ]]; then
    fail "$name: wrote to stdout or made the output directory"
  else
    pass "$name: $(cat "$TMP/err")"
  fi
}
B="$FAKE"
O="$TMP/bad-out"
usage_error unknown-option "$SINGLE" --bogus "$B" "$O"
usage_error seed-word "$SINGLE" --seeds "1 x" "$B" "$O"
usage_error seed-zero-count "$SINGLE" --seeds 0 "$B" "$O"
usage_error seed-twice "$SINGLE" --seeds "1 2 2" "$B" "$O"
usage_error seed-backwards "$SINGLE" --seeds 5-2 "$B" "$O"
usage_error bad-ties "$SINGLE" --ties fair "$B" "$O"
usage_error bad-explorer "$SINGLE" --explorers "curious greedy" "$B" "$O"
usage_error bad-imperfection "$SINGLE" --imperfection "0 x" "$B" "$O"
usage_error bad-cap "$SINGLE" --cap 0 "$B" "$O"
usage_error value-missing "$SINGLE" "$B" "$O" --seeds
usage_error two-modes "$SINGLE" --slurm --manifest-only "$B" "$O"
usage_error one-positional "$SINGLE" "$B"
usage_error no-binary "$SINGLE" "$TMP/nowhere" "$O"
usage_error table-bad-schedule "$TABLE" --schedules "lockstep sometimes" "$B" "$O"
usage_error table-no-cap "$TABLE" --cap 100 "$B" "$O"
usage_error table-bad-transitions "$TABLE" --transitions -3 "$B" "$O"
usage_error table-bad-ties "$TABLE" --ties "random random" "$B" "$O"

# ---------------------------------------------------------------- manifests
# expect_manifest NAME OUT LINES: OUT/manifest.txt has LINES lines, as many distinct run
# directories, and no run was made.
expect_manifest() {
  local name=$1 out=$2 want=$3 lines distinct
  lines=$(wc -l <"$out/manifest.txt")
  distinct=$(run_dirs "$out/manifest.txt" | sort -u | wc -l)
  if ((lines != want || distinct != want)); then
    fail "$name: $lines lines, $distinct distinct run dirs, expected $want"
  elif [[ -n $(explore_calls) ]]; then
    fail "$name: runs were made"
  else
    pass "$name: $want lines, distinct run dirs"
  fi
}
M="$TMP/manifests"
if bash "$SINGLE" --manifest-only "$FAKE" "$M/single" >/dev/null 2>"$TMP/err"; then
  expect_manifest single-default "$M/single" 30
  m="$M/single/manifest.txt"
  if [[ $(grep -c -- '--explorer curious .*--transitions 4000 --ties random --imperfection 1 ' "$m") == 10 &&
        $(grep -c -- '--until-covered' "$m") == 20 &&
        $(grep -- '--until-covered' "$m" | grep -c -- '--transitions 20000') == 20 &&
        $(grep -c -- '--explorer curious .*--until-covered' "$m") == 0 ]] &&
      grep -q -- "--out $M/single/least-tried-ties_random-imp1-seed10 " "$m"; then
    pass "single-default: lengths, caps and names"
  else
    fail "single-default: wrong flags or names in $(head -3 "$m")"
  fi
else
  fail "single --manifest-only: $(cat "$TMP/err")"
fi
if bash "$SINGLE" --manifest-only --explorers curious --imperfection "0 1 3.0" --seeds 5 \
    "$FAKE" "$M/sensitivity" >/dev/null 2>"$TMP/err"; then
  expect_manifest sensitivity "$M/sensitivity" 15
  for imp in 0 1 3; do
    n=$(run_dirs "$M/sensitivity/manifest.txt" | grep -c -- "/curious-ties_random-imp$imp-seed")
    ((n == 5)) || fail "sensitivity: $n runs with imperfection $imp, expected 5"
  done
else
  fail "sensitivity --manifest-only: $(cat "$TMP/err")"
fi
if bash "$TABLE" --manifest-only --seeds "2 4-5" --ties "random index" \
    "$FAKE" "$M/table" >/dev/null 2>"$TMP/err"; then
  # 3 seeds x 2 schedules x 2 tie rules x 2 explorers
  expect_manifest table "$M/table" 24
  m="$M/table/manifest.txt"
  if [[ $(grep -c -- '--transitions 18000 --ties index --schedule async ' "$m") == 6 ]] &&
      grep -q -- "--out $M/table/random-lockstep-ties_index-seed5 " "$m"; then
    pass "table: flags and names"
  else
    fail "table: wrong flags or names in $(head -3 "$m")"
  fi
else
  fail "table --manifest-only: $(cat "$TMP/err")"
fi

# ---------------------------------------------------------------- Slurm
S="$TMP/slurm"
if bash "$SINGLE" --slurm --seeds 2 --explorers "curious random" "$FAKE" "$S" >"$TMP/out" 2>"$TMP/err"; then
  if grep -qx '#SBATCH --array=1-4' "$S/study.sbatch" && grep -q "sbatch $S/study.sbatch" "$TMP/out" &&
      [[ -z $(explore_calls) ]]; then
    pass "slurm: study.sbatch for 4 tasks, nothing run"
  else
    fail "slurm: no '#SBATCH --array=1-4', no submit hint, or runs made"
  fi
  # Tasks run from anywhere, as Slurm starts them in the submit directory.
  (cd / && SLURM_ARRAY_TASK_ID=1 bash "$S/study.sbatch" >/dev/null 2>&1) || fail "slurm: task 1 failed"
  (cd / && SLURM_ARRAY_TASK_ID=2 bash "$S/study.sbatch" >/dev/null 2>&1) || fail "slurm: task 2 failed"
  want=$(run_dirs "$S/manifest.txt" | head -2 | sort)
  made=$(find "$S" -name summary.json -printf '%h\n' | sort)
  if [[ $made == "$want" && $(explore_calls) == "$want" ]]; then
    pass "slurm: tasks 1 and 2 made exactly $(xargs -n1 basename <<<"$want" | tr '\n' ' ')"
  else
    fail "slurm: tasks 1 and 2 made [$made], expected [$want]"
  fi
  if (SLURM_ARRAY_TASK_ID=5 bash "$S/study.sbatch" >/dev/null 2>&1) ||
      (unset SLURM_ARRAY_TASK_ID; bash "$S/study.sbatch" >/dev/null 2>&1); then
    fail "slurm: task 5 of 4, or no task id, exited 0"
  else
    pass "slurm: task 5 of 4 and a missing task id are refused"
  fi
else
  fail "single --slurm: $(cat "$TMP/err")"
fi

# ---------------------------------------------------------------- local runs, skipping
L="$TMP/local"
if bash "$SINGLE" --seeds 3 --jobs 2 "$FAKE" "$L" >"$TMP/out" 2>"$TMP/err"; then
  reports=$(grep -c '^report ' "$FAKE_CALLS")
  report_out=$(grep -c "^report .* --out $L/figures/ties_random-imp1$" "$FAKE_CALLS")
  calls=$(explore_calls)
  if [[ $(wc -l <<<"$calls") == 9 && $calls == "$(run_dirs "$L/manifest.txt" | sort)" &&
        -s $L/study.json && -s $L/study.md ]] &&
      grep -q "^| curious | random | 1 | 3 | 200 | 150 to 250 | 1: 100, 2: 200, 3: 300 |" "$TMP/out" &&
      ((reports == 1 && report_out == 1)); then
    pass "local: 9 runs through parallel, statistics, one report"
  else
    fail "local: calls [$calls], $reports reports, stdout $(head -c 800 "$TMP/out")"
  fi
  : >"$FAKE_CALLS"
  for d in "$L"/*-seed*/; do touch "$d/untouched"; done
  "$PY" - "$L/random-ties_random-imp1-seed2/summary.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1])); s["interrupted"] = True; json.dump(s, open(sys.argv[1], "w"))
EOF
  rm "$L/curious-ties_random-imp1-seed3/summary.json"
  bash "$SINGLE" --seeds 3 --jobs 2 "$FAKE" "$L" >/dev/null 2>"$TMP/err" || fail "rerun: $(cat "$TMP/err")"
  want=$(printf '%s\n' "$L/curious-ties_random-imp1-seed3" "$L/random-ties_random-imp1-seed2")
  kept=$(find "$L" -name untouched | wc -l)
  if [[ $(explore_calls) == "$want" ]] && ((kept == 7)); then
    pass "rerun: only the interrupted and the summary-less run ran again"
  else
    fail "rerun: $kept of 7 finished runs untouched; calls differ from [$want]"
  fi
  bash "$SINGLE" --seeds 4 --jobs 2 "$FAKE" "$L" >/dev/null 2>"$TMP/err" || fail "extend: $(cat "$TMP/err")"
  if [[ $(explore_calls | wc -l) == 3 ]] &&
      [[ $("$PY" -c 'import json,sys; print(json.load(open(sys.argv[1]))["groups"][0]["explorers"]["curious"]["seeds"])' "$L/study.json") == "[1, 2, 3, 4]" ]]; then
    pass "extend: a fourth seed runs 3 runs, statistics over 4 seeds"
  else
    fail "extend: wrong number of runs or seeds in study.json"
  fi
  : >"$FAKE_CALLS"
  FAKE_FAIL_SEED=5 bash "$SINGLE" --seeds 4-5 --jobs 2 "$FAKE" "$L" >/dev/null 2>"$TMP/err"
  rc=$?
  if ((rc == 1)) && grep -q "3 of 6 runs are not finished" "$TMP/err" && grep -q "^FAIL .*-seed5 " "$TMP/err" &&
      [[ $("$PY" -c 'import json,sys; print(json.load(open(sys.argv[1]))["groups"][0]["explorers"]["curious"]["seeds"])' "$L/study.json") == "[4]" ]]; then
    pass "failed runs: exit 1, reported, statistics over the finished ones"
  else
    fail "failed runs: exit $rc, stderr $(head -c 500 "$TMP/err")"
  fi
else
  fail "single local: $(cat "$TMP/err")"
fi
: >"$FAKE_CALLS"

T="$TMP/table-local"
if bash "$TABLE" --seeds 2 --transitions 50 "$FAKE" "$T" >"$TMP/out" 2>"$TMP/err"; then
  lockstep=$(grep -c "^report .*-lockstep-ties_random-seed1.* --out $T/figures/lockstep-ties_random$" "$FAKE_CALLS")
  async=$(grep "^report .* --out $T/figures/async-ties_random$" "$FAKE_CALLS" | grep -o -- '-seed' | wc -l)
  n=$(explore_calls | wc -l)
  if ((n == 8 && lockstep == 1 && async == 4)) && ! grep -q "^report .*lockstep.*async" "$FAKE_CALLS" &&
      grep -q "^| curious | async | random | 1 | left arm | 2 | 3.0 % |" "$TMP/out"; then
    pass "table local: 8 runs, one report per schedule, shares"
  else
    fail "table local: $n runs, reports: $(grep '^report' "$FAKE_CALLS" | head -c 600)"
  fi
else
  fail "table local: $(cat "$TMP/err")"
fi

# ---------------------------------------------------------------- statistics
# summary DIR JSON: a fabricated run.
summary() { mkdir -p "$1" && printf '%s\n' "$2" >"$1/summary.json"; }
F="$TMP/fab"
for i in 1 2 3; do
  summary "$F/c$i" "{\"experiment\":\"single-arm\",\"explorer\":\"curious\",\"seed\":$i,\"transitions\":4000,\"wall_seconds\":4,\"interrupted\":false,\"first_full_coverage\":$((100 * i)),\"tie_rule\":\"random\",\"imperfection\":1}"
  summary "$F/l$i" "{\"experiment\":\"single-arm\",\"explorer\":\"least-tried\",\"seed\":$i,\"transitions\":$((300 + 100 * i)),\"wall_seconds\":2,\"interrupted\":false,\"first_full_coverage\":$((300 + 100 * i)),\"tie_rule\":\"random\",\"imperfection\":1}"
  summary "$F/r$i" "{\"experiment\":\"single-arm\",\"explorer\":\"random\",\"seed\":$i,\"transitions\":20000,\"wall_seconds\":20,\"interrupted\":false,\"first_full_coverage\":null,\"tie_rule\":\"random\",\"imperfection\":1}"
done
if "$PY" "$STATS" single-arm --cap 20000 --json "$F/s1.json" "$F"/c? "$F"/l? "$F"/r? >"$F/s1.md" 2>"$TMP/err" &&
    "$PY" "$STATS" single-arm --cap 20000 --json "$F/s2.json" "$F"/r? "$F"/l? "$F"/c? >/dev/null 2>>"$TMP/err"; then
  check=$("$PY" - "$F/s1.json" <<'EOF'
import json, sys
g = json.load(open(sys.argv[1]))["groups"][0]
c, l, r = (g["explorers"][e] for e in ("curious", "least-tried", "random"))
ratio = g["ratio_curious_least_tried"]
lo, hi = ratio["interval95"]
problems = []
if (c["median"], c["q25"], c["q75"], c["first_full_coverage"]) != (200, 150, 250, [100, 200, 300]):
    problems.append(f"curious {c}")
if l["median"] != 500 or l["wall_seconds_per_1000"] != 4.0:
    problems.append(f"least-tried {l}")
if r["median"] != ">20000" or r["first_full_coverage"] != [">20000"] * 3:
    problems.append(f"random {r}")
if abs(ratio["median_ratio"] - 0.4) > 1e-12:
    problems.append(f"ratio {ratio}")
# Every resampled ratio lies between the smallest and largest possible ones.
if not (100 / 600 <= lo < 0.4 < hi <= 300 / 400):
    problems.append(f"interval {lo}-{hi} does not hold 0.4 inside [1/6, 3/4]")
print("; ".join(problems))
EOF
)
  if [[ -z $check ]]; then pass "stats single-arm: medians, quartiles, censored runs, ratio 0.4 inside its interval"; else fail "stats single-arm: $check"; fi
  # The same numbers whatever the order of the run directories (the bootstrap resamples
  # seeds in seed order, not argument order).
  strip='import json, sys
def strip(x):
    if isinstance(x, dict): return {k: strip(v) for k, v in x.items() if k not in ("runs", "dir")}
    if isinstance(x, list): return [strip(v) for v in x]
    return x
print(json.dumps(strip(json.load(open(sys.argv[1])))))'
  if [[ $("$PY" -c "$strip" "$F/s1.json") == "$("$PY" -c "$strip" "$F/s2.json")" ]]; then
    pass "stats: numbers do not depend on the order of the runs"
  else
    fail "stats: numbers differ with the order of the runs"
  fi
  grep -q "percentile bootstrap, 10 000 resamples" "$F/s1.md" ||
    fail "stats: markdown does not name the percentile bootstrap"
else
  fail "stats single-arm: $(cat "$TMP/err")"
fi

# A median beyond the cap has no ratio; a quartile beyond it shows as >cap.
summary "$F/l4" '{"experiment":"single-arm","explorer":"least-tried","seed":4,"transitions":20000,"wall_seconds":2,"interrupted":false,"first_full_coverage":null,"tie_rule":"random","imperfection":1}'
summary "$F/l5" '{"experiment":"single-arm","explorer":"least-tried","seed":5,"transitions":20000,"wall_seconds":2,"interrupted":false,"first_full_coverage":null,"tie_rule":"random","imperfection":1}'
if "$PY" "$STATS" single-arm --json "$F/s3.json" "$F"/c? "$F"/l1 "$F"/l2 "$F"/l4 >/dev/null 2>"$TMP/err" &&
    "$PY" "$STATS" single-arm --json "$F/s4.json" "$F"/c? "$F"/l1 "$F"/l4 "$F"/l5 >/dev/null 2>>"$TMP/err"; then
  got=$("$PY" -c '
import json, sys
a, b = (json.load(open(p))["groups"][0] for p in sys.argv[1:])
print(a["explorers"]["least-tried"]["median"], a["explorers"]["least-tried"]["q75"],
      b["explorers"]["least-tried"]["median"], b["ratio_curious_least_tried"]["median_ratio"])' "$F/s3.json" "$F/s4.json")
  if [[ $got == "500 >20000 >20000 None" ]]; then pass "stats: censored runs rank last"; else fail "stats censored: got '$got'"; fi
else
  fail "stats censored: $(cat "$TMP/err")"
fi

# Table: left-arm shares 10/20/30 % against 5/10/15 %, one run slower than 15 minutes.
for i in 1 2 3; do
  for e in curious random; do
    if [[ $e == curious ]]; then near=$((10 * i)) wall=100; else near=$((5 * i)) wall=$((i == 3 ? 901 : 50)); fi
    summary "$F/t$e$i" "{\"experiment\":\"table\",\"explorer\":\"$e\",\"seed\":$i,\"transitions\":600,\"wall_seconds\":$wall,\"interrupted\":false,\"schedule\":\"async\",\"agents\":{\"torso\":{\"transitions\":200},\"left_arm\":{\"transitions\":100,\"near_table\":$near},\"right_arm\":{\"transitions\":300,\"near_table\":$near}}}"
  done
done
if "$PY" "$STATS" table --json "$F/t.json" "$F"/t* >"$F/t.md" 2>"$TMP/err"; then
  check=$("$PY" - "$F/t.json" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
g = j["groups"][0]
left = g["explorers"]["curious"]["left_arm"]
d = g["difference_curious_random"]["left_arm"]
lo, hi = d["interval95"]
problems = []
if abs(left["median"] - 0.2) > 1e-12 or abs(g["explorers"]["random"]["left_arm"]["median"] - 0.1) > 1e-12:
    problems.append(f"medians {left}")
if abs(d["median_difference"] - 0.1) > 1e-12 or not (-0.05 <= lo < 0.1 < hi <= 0.25):
    problems.append(f"difference {d}")
if j["slowest_run"]["wall_seconds"] != 901 or j["slowest_run"]["under_15_minutes"]:
    problems.append(f"slowest {j['slowest_run']}")
if g["explorers"]["random"]["wall_seconds"] != {"median": 50, "max": 901}:
    problems.append(f"wall {g['explorers']['random']['wall_seconds']}")
print("; ".join(problems))
EOF
)
  if [[ -z $check ]] && grep -q "every run under 15 minutes: NO" "$F/t.md"; then
    pass "stats table: shares, difference 10 points inside its interval, slowest run"
  else
    fail "stats table: $check"
  fi
else
  fail "stats table: $(cat "$TMP/err")"
fi

# stats_error NAME PATTERN ARGS...: exit 2, one "study_stats: " line matching PATTERN.
stats_error() {
  local name=$1 pattern=$2; shift 2
  "$PY" "$STATS" "$@" >"$TMP/out" 2>"$TMP/err"
  local rc=$?
  if ((rc == 2)) && [[ $(wc -l <"$TMP/err") == 1 ]] && grep -qE "^study_stats: .*$pattern" "$TMP/err" &&
      [[ ! -s $TMP/out ]]; then
    pass "$name: $(cat "$TMP/err")"
  else
    fail "$name: exit $rc, stderr $(head -c 500 "$TMP/err")"
  fi
}
mkdir -p "$F/empty" "$F/broken" "$F/typo"
printf '{"experiment": "single-arm", ' >"$F/broken/summary.json"
summary "$F/typo" '{"experiment":"single-arm","explorer":"random","seed":1,"transitions":5,"wall_seconds":1,"first_full_coverage":"soon"}'
stats_error stats-missing "empty: summary.json: missing" single-arm "$F/c1" "$F/empty"
stats_error stats-malformed "broken: summary.json: not valid JSON" single-arm "$F/broken"
stats_error stats-wrong-type "'first_full_coverage' must be" single-arm "$F/typo"
stats_error stats-wrong-experiment "a table run, not single-arm" single-arm "$F/tcurious1"
stats_error stats-same-run "the same run as" single-arm "$F/c1" "$F/c1/"
stats_error stats-no-runs "RUN_DIR" single-arm

# ---------------------------------------------------------------- the real program
# Tiny studies: every flag the scripts pass must exist, and real summaries must give
# statistics. Five transitions per agent take seconds.
RB="$TMP/real-build"
mkdir -p "$RB"
ln -s "$(cd "$(dirname "$REAL")" && pwd)/$(basename "$REAL")" "$RB/curious"
if bash "$SINGLE" --seeds 1 --explorers "curious least-tried" --transitions 5 --cap 5 --imperfection 0 \
    "$RB" "$TMP/real-single" >"$TMP/out" 2>"$TMP/err"; then
  if grep -q "^| least-tried | random | 0 | 1 | >5 |" "$TMP/out" && [[ -d $TMP/real-single/figures/ties_random-imp0 ]]; then
    pass "real single-arm study: 2 runs, statistics, figures"
  else
    fail "real single-arm study: $(head -c 1500 "$TMP/out")"
  fi
else
  fail "real single-arm study: $(tail -c 1500 "$TMP/err"; cat "$TMP"/real-single/logs/*.log 2>/dev/null | head -5)"
fi
if bash "$TABLE" --seeds 1 --schedules async --ties index --transitions 5 \
    "$RB" "$TMP/real-table" >"$TMP/out" 2>"$TMP/err"; then
  if grep -q "^| random | async | index | " "$TMP/out" && [[ -d $TMP/real-table/figures/async-ties_index ]]; then
    pass "real table study: 2 runs, statistics, figures"
  else
    fail "real table study: $(head -c 1500 "$TMP/out")"
  fi
else
  fail "real table study: $(tail -c 1500 "$TMP/err"; cat "$TMP"/real-table/logs/*.log 2>/dev/null | head -5)"
fi

# ---------------------------------------------------------------- the planner study
PLANNERS="$SRC/scripts/planner_study.sh"
usage_error "planner study: unknown experiment" "$PLANNERS" --experiments maze "$FAKE" "$TMP/bad-out"
usage_error "planner study: a cost that is no number" "$PLANNERS" --costs "0.1 x" "$FAKE" "$TMP/bad-out"
usage_error "planner study: trials 0" "$PLANNERS" --trials 0 "$FAKE" "$TMP/bad-out"
usage_error "planner study: a cost of 0" "$PLANNERS" --costs "0 1" "$FAKE" "$TMP/bad-out"
: >"$FAKE_CALLS"
if bash "$PLANNERS" --seeds 2 --experiments moving-box --trials 7 "$FAKE" "$TMP/planners" \
  >"$TMP/out" 2>"$TMP/err"; then
  explores=$(grep -c '^explore ' "$FAKE_CALLS")
  compare=$(grep '^compare-planners ' "$FAKE_CALLS")
  if ((explores == 2)) && [[ $compare == *"--model $TMP/planners/moving-box/curious-seed1 --model $TMP/planners/moving-box/curious-seed2 "* ]] &&
    [[ $compare == *"--trials 7 "* && $compare == *"--off-plan-costs 0.3,1,3,10"* ]] &&
    grep -q "| mdp | fake |" "$TMP/out"; then
    pass "planner study: two explorations, one comparison of both models"
  else
    fail "planner study: $explores explorations, comparison '$compare'"
  fi
  : >"$FAKE_CALLS"
  bash "$PLANNERS" --seeds 2 --experiments moving-box "$FAKE" "$TMP/planners" >/dev/null 2>&1
  if ! grep -q '^explore ' "$FAKE_CALLS"; then
    pass "planner study: finished explorations are not run again"
  else
    fail "planner study: explored again: $(cat "$FAKE_CALLS")"
  fi
else
  fail "planner study: $(tail -c 800 "$TMP/err")"
fi

if ((failures)); then
  echo "$failures check(s) failed" >&2
  exit 1
fi
echo "all study checks passed"
