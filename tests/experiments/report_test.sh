#!/usr/bin/env bash
# Test of scripts/report.py and scripts/interest.py on fake runs from scripts/make_fake_run.py
# (no real run needed).
#   bash tests/experiments/report_test.sh SOURCE_DIR
# Checks that every expected figure is written and is a PNG, that stdout lists exactly the
# PNGs written, that runs of different tie rules are separate groups, that interest.py
# prints its table, spike and correlation lines (and --json, --aggregate), and that bad
# input exits 2 with one line on stderr and no traceback.
set -u

SRC=${1:?usage: report_test.sh SOURCE_DIR}
PY=/usr/bin/python3  # Debian's interpreter, the one with matplotlib and numpy
REPORT="$SRC/scripts/report.py"
FAKE="$SRC/scripts/make_fake_run.py"
INTEREST="$SRC/scripts/interest.py"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/report_test.XXXXXX")
trap 'rm -rf "$TMP"' EXIT

failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
pass() { echo "ok: $*"; }

# fake OUT ARGS...: a fake run, or the test stops (nothing else can work without it).
fake() {
  local out=$1; shift
  if ! "$PY" "$FAKE" "$TMP/$out" "$@" >"$TMP/fake.log" 2>&1; then
    cat "$TMP/fake.log" >&2
    echo "FAIL: make_fake_run.py $out $*" >&2
    exit 1
  fi
}

PNG_SIGNATURE="89504e470d0a1a0a"
is_png() {
  [[ -s "$1" ]] && [[ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" == "$PNG_SIGNATURE" ]]
}

# expect_figures NAME DIR "STDOUT" FIG...: every FIG is a PNG in DIR and stdout lists
# exactly those paths.
expect_figures() {
  local name=$1 dir=$2 stdout=$3; shift 3
  local ok=1 expected=""
  for fig in "$@"; do
    if is_png "$dir/$fig"; then :; else fail "$name: $dir/$fig missing or not a PNG"; ok=0; fi
    expected+="$dir/$fig"$'\n'
  done
  if [[ "$(sort <<<"$stdout")" != "$(sort <<<"${expected%$'\n'}")" ]]; then
    fail "$name: stdout lists [$stdout], expected [${expected%$'\n'}]"
    ok=0
  fi
  ((ok)) && pass "$name: $# figures"
}

# run_ok NAME ARGS...: report exits 0 with empty stderr; its stdout in $OUT.
run_ok() {
  local name=$1; shift
  OUT=$("$PY" "$REPORT" "$@" 2>"$TMP/err")
  local rc=$?
  if ((rc != 0)) || [[ -s "$TMP/err" ]]; then
    fail "$name: exit $rc, stderr: $(head -c 2000 "$TMP/err")"
    return 1
  fi
}

# expect_error NAME PATTERN ARGS...: exit 2, nothing on stdout, exactly one stderr line
# starting with "report: " and matching PATTERN (grep -E), no traceback.
expect_error() {
  local name=$1 pattern=$2; shift 2
  "$PY" "$REPORT" "$@" >"$TMP/out" 2>"$TMP/err"
  local rc=$? lines
  lines=$(wc -l <"$TMP/err")
  if ((rc != 2)); then
    fail "$name: exit $rc, expected 2 (stderr: $(head -c 2000 "$TMP/err"))"
  elif ((lines != 1)); then
    fail "$name: $lines lines on stderr, expected 1: $(head -c 2000 "$TMP/err")"
  elif ! grep -qE "^report: " "$TMP/err" || ! grep -qE -- "$pattern" "$TMP/err"; then
    fail "$name: message '$(cat "$TMP/err")' does not match /^report: .*$pattern/"
  elif grep -q Traceback "$TMP/err" || [[ -s "$TMP/out" ]]; then
    fail "$name: traceback or stdout output"
  else
    pass "$name: $(cat "$TMP/err")"
  fi
}

SINGLE_FIGS=(coverage.png distributions.png reward_decay.png mdp.png)
TABLE_FIGS=(tries_per_agent.png interesting_outcomes.png)
COMPARE_FIGS=(coverage_compare.png first_coverage.png distributions_compare.png)

# ---------------------------------------------------------------- fake runs
fake curious1 --explorer curious --seed 1 --transitions 1500
fake curious2 --explorer curious --seed 2 --transitions 1500
fake random1 --explorer random --seed 1 --transitions 1500
fake lt1 --explorer least-tried --seed 1 --transitions 1500
fake lt2 --explorer least-tried --seed 2 --transitions 1200
fake table1 --experiment table --explorer curious --seed 1 --transitions 600
fake table2 --experiment table --explorer random --seed 2 --transitions 600
fake tie1 --explorer curious --seed 3 --transitions 1500 --tie-rule random --imperfection 0

# ---------------------------------------------------------------- figures
if run_ok single "$TMP/curious1"; then
  expect_figures single "$TMP/curious1/figures" "$OUT" "${SINGLE_FIGS[@]}"
fi
if run_ok single-out "$TMP/lt1" --out "$TMP/lt1-figs"; then
  expect_figures single-out "$TMP/lt1-figs" "$OUT" "${SINGLE_FIGS[@]}"
fi
if run_ok table "$TMP/table1"; then
  expect_figures table "$TMP/table1/figures" "$OUT" "${TABLE_FIGS[@]}"
fi
if run_ok compare "$TMP"/curious1 "$TMP"/curious2 "$TMP"/random1 "$TMP"/lt1 "$TMP"/lt2 \
    --out "$TMP/compare"; then
  expect_figures compare "$TMP/compare" "$OUT" "${COMPARE_FIGS[@]}"
fi
if run_ok compare-table "$TMP/table1" "$TMP/table2" --out "$TMP/compare-table"; then
  expect_figures compare-table "$TMP/compare-table" "$OUT" near_table_compare.png
fi
if run_ok compare-mixed "$TMP/curious1" "$TMP/random1" "$TMP/table1" "$TMP/table2" \
    --out "$TMP/compare-mixed"; then
  expect_figures compare-mixed "$TMP/compare-mixed" "$OUT" "${COMPARE_FIGS[@]}" \
    near_table_compare.png
fi

# Runs of another tie rule / imperfection are a group of their own, labelled by what differs.
# groups_of RUN_DIR...: report.py's comparison groups, "label xN; ..."
groups_of() {
  "$PY" - "$REPORT" "$@" 2>&1 <<'EOF'
import importlib.util, sys
spec = importlib.util.spec_from_file_location("report", sys.argv[1])
report = importlib.util.module_from_spec(spec)
spec.loader.exec_module(report)
groups = report.by_explorer([report.Run(d) for d in sys.argv[2:]])
print("; ".join("%s x%d" % (g.label, len(rs)) for g, rs in groups.items()))
EOF
}
if run_ok compare-ties "$TMP/curious1" "$TMP/curious2" "$TMP/tie1" "$TMP/random1" \
    --out "$TMP/compare-ties"; then
  expect_figures compare-ties "$TMP/compare-ties" "$OUT" "${COMPARE_FIGS[@]}"
fi
labels=$(groups_of "$TMP/curious1" "$TMP/curious2" "$TMP/tie1" "$TMP/random1")
want="curious (AC) (ties index, imperfection 1) x2; curious (AC) (ties random, imperfection 0) x1; random (RAND) (ties index, imperfection 1) x1"
if [[ "$labels" == "$want" ]]; then pass "compare-ties groups: $labels"
else fail "compare-ties groups: [$labels], expected [$want]"; fi
labels=$(groups_of "$TMP/curious1" "$TMP/curious2" "$TMP/random1")
want="curious (AC) x2; random (RAND) x1"
if [[ "$labels" == "$want" ]]; then pass "compare-same groups: $labels"
else fail "compare-same groups: [$labels], expected [$want]"; fi

# A model where nothing was deflected: mdp.png must still be drawn.
cp -r "$TMP/curious2" "$TMP/boring"
rm -rf "$TMP/boring/figures"
"$PY" - "$TMP/boring/model.json" <<'EOF'
import json, sys
path = sys.argv[1]
model = json.load(open(path))
for e in model["state_actions"]:
    e["outcomes"] = [{"state": e["state"], "count": 2}, {"state": e["goal"], "count": 2 + e["tries"]}]
json.dump(model, open(path, "w"))
EOF
if run_ok no-interesting "$TMP/boring"; then
  expect_figures no-interesting "$TMP/boring/figures" "$OUT" "${SINGLE_FIGS[@]}"
fi

# ---------------------------------------------------------------- bad input
mkdir -p "$TMP/empty"
expect_error missing-dir "no such directory" "$TMP/nope"
expect_error missing-summary "summary.json: missing" "$TMP/empty"

cp -r "$TMP/random1" "$TMP/malformed"
printf '{"experiment": "single-arm", "explorer": ' >"$TMP/malformed/summary.json"
expect_error malformed-json "summary.json: not valid JSON" "$TMP/malformed"

cp -r "$TMP/random1" "$TMP/nofield"
"$PY" - "$TMP/nofield/summary.json" <<'EOF'
import json, sys
path = sys.argv[1]
s = json.load(open(path))
del s["tries"]
json.dump(s, open(path, "w"))
EOF
expect_error missing-field "missing field 'tries'" "$TMP/nofield"

cp -r "$TMP/random1" "$TMP/badtype"
"$PY" - "$TMP/badtype/summary.json" <<'EOF'
import json, sys
path = sys.argv[1]
s = json.load(open(path))
s["first_full_coverage"] = "soon"
json.dump(s, open(path, "w"))
EOF
expect_error wrong-type "'first_full_coverage' must be" "$TMP/badtype"

cp -r "$TMP/table1" "$TMP/table-nofield"
"$PY" - "$TMP/table-nofield/summary.json" <<'EOF'
import json, sys
path = sys.argv[1]
s = json.load(open(path))
del s["agents"]["left_arm"]["near_table_curve"]
json.dump(s, open(path, "w"))
EOF
expect_error table-missing-field "agents.left_arm: missing field 'near_table_curve'" \
  "$TMP/table-nofield"

cp -r "$TMP/random1" "$TMP/nomodel"
rm -f "$TMP/nomodel/model.json"
rm -rf "$TMP/nomodel/figures"
expect_error missing-model "model.json: missing" "$TMP/nomodel"
[[ -e "$TMP/nomodel/figures" ]] && fail "missing-model: figures written before the error"

cp -r "$TMP/random1" "$TMP/badcsv"
echo "12,oops,1" >>"$TMP/badcsv/rewards.csv"
expect_error bad-rewards "rewards.csv: line" "$TMP/badcsv"

# A bad run among good ones is reported, by its directory, in comparison mode too.
expect_error compare-bad "empty: summary.json: missing" "$TMP/curious1" "$TMP/empty" --out "$TMP/c2"
expect_error compare-no-out "--out" "$TMP/curious1" "$TMP/random1"
expect_error out-parent-missing "parent directory does not exist" \
  "$TMP/curious1" "$TMP/random1" --out "$TMP/no/such/dir"
expect_error no-args "RUN_DIR"

# ---------------------------------------------------------------- interest.py
SPIKE='^  spikes: ([0-2]{4}->[0-2]{4} \([0-9]+, (deflected|surprising|varying|plain)\)(, |$)){5}'
CORR='correlation of tries with 1/in-degree of the goal: Pearson (-?[0-9.]+|n/a), Spearman (-?[0-9.]+|n/a)$'
"$PY" "$INTEREST" "$TMP/curious1" "$TMP/tie1" "$TMP/table1" --json "$TMP/interest.json" \
  >"$TMP/out" 2>"$TMP/err"
rc=$?
if ((rc != 0)) || [[ -s "$TMP/err" ]]; then
  fail "interest: exit $rc, stderr: $(head -c 2000 "$TMP/err")"
elif (($(grep -c '^| curious1 | right_arm | ' "$TMP/out") != 1)) \
    || (($(grep -cE '^\| table1 \| (left|right)_arm \| ' "$TMP/out") != 2)); then
  fail "interest: table rows missing: $(cat "$TMP/out")"
elif (($(grep -cE "$SPIKE" "$TMP/out") != 4)) || (($(grep -cE "$CORR" "$TMP/out") != 4)) \
    || (($(grep -cE '^  percentiles: deflected ' "$TMP/out") != 4)); then
  fail "interest: expected 4 spike, correlation and percentile lines: $(cat "$TMP/out")"
elif ! grep -qE '^\| table1 \| (-?[01]\.[0-9]{2}) \|$' "$TMP/out" \
    || grep -qE '^\| curious1 \| -?[01]\.' "$TMP/out"; then
  fail "interest: one left/right similarity row, for the table run only: $(cat "$TMP/out")"
elif ! "$PY" -c 'import json, sys
d = json.load(open(sys.argv[1]))
r = d["runs"]
assert len(r) == 4 and [x["tie_rule"] for x in r] == ["index", "random", "index", "index"]
assert all(len(x["spikes"]) == 5 and "pearson" in x["correlation_tries_inverse_in_degree"] for x in r)' \
    "$TMP/interest.json" 2>"$TMP/err"; then
  fail "interest --json: $(head -c 2000 "$TMP/err")"
else
  pass "interest: table, spikes, correlations, percentiles, --json"
fi
"$PY" "$INTEREST" --aggregate "$TMP/curious1" "$TMP/curious2" "$TMP/tie1" "$TMP/random1" \
  >"$TMP/out" 2>"$TMP/err"
rc=$?
if ((rc != 0)) || [[ -s "$TMP/err" ]]; then
  fail "interest --aggregate: exit $rc, stderr: $(head -c 2000 "$TMP/err")"
elif ! grep -qE '^\| curious \| index \| 1 \| right_arm \| 2 \| 1500 \| ' "$TMP/out" \
    || ! grep -qE '^\| curious \| random \| 0 \| right_arm \| 1 \| ' "$TMP/out" \
    || ! grep -qE '^\| random \| index \| 1 \| right_arm \| 1 \| ' "$TMP/out"; then
  fail "interest --aggregate: groups missing: $(cat "$TMP/out")"
else
  pass "interest --aggregate: 3 groups"
fi

# interest_error NAME PATTERN ARGS...: exit 2, nothing on stdout, one stderr line
# "interest: ..." matching PATTERN, no traceback.
interest_error() {
  local name=$1 pattern=$2; shift 2
  "$PY" "$INTEREST" "$@" >"$TMP/out" 2>"$TMP/err"
  local rc=$? lines
  lines=$(wc -l <"$TMP/err")
  if ((rc != 2)) || ((lines != 1)) || [[ -s "$TMP/out" ]] || grep -q Traceback "$TMP/err" \
      || ! grep -qE -- "^interest: .*$pattern" "$TMP/err"; then
    fail "interest $name: exit $rc, $lines stderr lines: $(head -c 2000 "$TMP/err")"
  else
    pass "interest $name: $(cat "$TMP/err")"
  fi
}
interest_error missing-dir "nope: no such directory" "$TMP/curious1" "$TMP/nope"
interest_error missing-summary "empty/summary.json: missing" "$TMP/empty"
interest_error malformed-json "malformed/summary.json: not valid JSON" "$TMP/malformed"
interest_error missing-model "nomodel/model.json: missing" "$TMP/nomodel"
interest_error missing-field "nofield/summary.json: missing field 'tries'" "$TMP/nofield"
interest_error no-args "usage"

if ((failures)); then
  echo "$failures check(s) failed" >&2
  exit 1
fi
echo "all report checks passed"
