#!/usr/bin/env bash
# Fuzzes every loader (docs/fuzzing.md): builds the libFuzzer harnesses of fuzz/ with clang,
# AddressSanitizer and UndefinedBehaviorSanitizer in their own tree (build-fuzz/, never the
# normal build), makes seed corpora from real files, and runs each harness in turn for
# SECONDS. Exits non-zero on any finding, naming the harness and the saved input.
#
#   scripts/fuzz.sh SECONDS [HARNESS ...]
#
# Harnesses: model samples reactive_config spec robot_description run_database oracle (default:
# all, one after the other). A finding is a crash or sanitizer report, an input taking over
# a second (-timeout=1), a leak, more than FUZZ_RSS_MB of memory (default 2048), or an error
# that is not the one-line error of the type the caller expects (fuzz/loaders.h).
#
# Kept in build-fuzz/ (out of git): corpus/HARNESS/ (what the fuzzer learnt, reused by the
# next run; delete it to start from the seeds alone), seeds/HARNESS/ (remade each run),
# findings/HARNESS/ (the saved inputs), logs/HARNESS.log. The seed runs are made with the
# normal build's program (BUILD_DIR, default build; built with `make build` if missing).
set -euo pipefail

usage() {
  sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
}
[ $# -ge 1 ] || usage
SECONDS_EACH=$1
shift
[[ "$SECONDS_EACH" =~ ^[1-9][0-9]*$ ]] || {
  echo "fuzz.sh: SECONDS must be a whole number >= 1, not '$SECONDS_EACH'" >&2
  exit 2
}
ALL=(model samples reactive_config spec robot_description run_database oracle)
HARNESSES=("${ALL[@]}")
if [ $# -gt 0 ]; then
  HARNESSES=("$@")
  for h in "${HARNESSES[@]}"; do
    [[ " ${ALL[*]} " == *" $h "* ]] || {
      echo "fuzz.sh: no harness '$h' (known: ${ALL[*]})" >&2
      exit 2
    }
  done
fi

ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"
FUZZ=${FUZZ_BUILD_DIR:-build-fuzz}
BUILD=${BUILD_DIR:-build}
RSS_MB=${FUZZ_RSS_MB:-2048}
JOBS=${JOBS:-$(nproc)}

# --- the harnesses ---------------------------------------------------------------------
if [ ! -f "$FUZZ/CMakeCache.txt" ]; then
  cmake -S fuzz -B "$FUZZ" -DCMAKE_CXX_COMPILER=clang++ >"$FUZZ.configure.log" 2>&1 ||
    { cat "$FUZZ.configure.log"; exit 1; }
fi
cmake --build "$FUZZ" -j "$JOBS"

# --- seed corpora from real files ------------------------------------------------------
if [ ! -x "$BUILD/curious" ]; then make build BUILD_DIR="$BUILD" JOBS="$JOBS"; fi
RUNS="$FUZZ/seed-runs"
make_run() {  # name, then explore's arguments; a run is made once and kept
  local out="$RUNS/$1"
  shift
  [ -f "$out/summary.json" ] && return
  rm -rf "$out"
  mkdir -p "$RUNS"
  "$BUILD/curious" explore "$@" --out "$out" >/dev/null
}
# The paper's lattice (81 states, one agent), a hand-made sample file of four states
# (small files, quick to mutate), and the table (three agents, with events).
make_run single-arm --spec experiments/icub-single-arm.yaml --transitions 30 --seed 1
make_run samples --spec experiments/icub-single-arm.yaml --transitions 5 --seed 2 \
  --samples fuzz/seeds/run-samples.txt --set agents.right_arm.k=2
make_run table --spec experiments/icub-table.yaml --transitions 3 --seed 3
# An oracle of a small world (the shoulder pitch and elbow: 9 states, k 4), made once.
if [ ! -f "$FUZZ/seed-oracle/oracle.json" ]; then
  rm -rf "$FUZZ/seed-oracle"
  "$BUILD/curious" oracle --experiment single-arm --set "agents.right_arm.joints=[r_shoulder_pitch, r_elbow]" \
    --set agents.right_arm.k=4 --repeats 2 --seed 3 --reference-transitions 40 \
    --out "$FUZZ/seed-oracle" >/dev/null
fi

SEEDS="$FUZZ/seeds"
rm -rf "$SEEDS"
for h in "${ALL[@]}"; do mkdir -p "$SEEDS/$h"; done
for run in "$RUNS"/*/; do
  name=$(basename "$run")
  for model in "$run"model*.json; do cp "$model" "$SEEDS/model/$name-$(basename "$model")"; done
  cp "$run/spec.yaml" "$SEEDS/spec/$name-spec.yaml"
  cp "$run/run.sqlite" "$SEEDS/run_database/$name.sqlite"
  # The same database in 512-byte pages and without WAL: fewer bytes to mutate.
  python3 - "$run/run.sqlite" "$SEEDS/run_database/$name-small.sqlite" <<'EOF'
import sqlite3, sys
source = sqlite3.connect(sys.argv[1])
source.execute("PRAGMA page_size = 512")
source.execute("VACUUM INTO ?", (sys.argv[2],))
source.close()
small = sqlite3.connect(sys.argv[2])
small.execute("PRAGMA journal_mode = DELETE")
small.close()
EOF
done
cp fuzz/seeds/samples/* "$SEEDS/samples/"
cp fuzz/seeds/run-samples.txt "$SEEDS/samples/"
cp fuzz/seeds/reactive_config/* "$SEEDS/reactive_config/"
cp fuzz/seeds/oracle/* "$SEEDS/oracle/"
cp "$FUZZ/seed-oracle/oracle.json" "$SEEDS/oracle/small-world.json"
cp experiments/*.yaml "$SEEDS/spec/"
for robot in robots/*/robot.yaml; do
  cp "$robot" "$SEEDS/robot_description/$(basename "$(dirname "$robot")").yaml"
done

# --- fuzzing, one harness at a time ----------------------------------------------------
# The harnesses write each input to a file: on a tmpfs that costs nothing, while on ext4 a
# rewritten file is flushed on close and the fuzzer waits for the disk.
if [ -d /dev/shm ] && [ -w /dev/shm ]; then
  WORK=$(mktemp -d /dev/shm/curious-fuzz.XXXXXX)
else
  mkdir -p "$FUZZ/tmp"
  WORK=$(mktemp -d "$ROOT/$FUZZ/tmp/curious-fuzz.XXXXXX")
fi
trap 'rm -rf "$WORK"' EXIT

found=0
summary=()
for h in "${HARNESSES[@]}"; do
  corpus="$FUZZ/corpus/$h"
  findings="$FUZZ/findings/$h"
  log="$FUZZ/logs/$h.log"
  mkdir -p "$corpus" "$findings" "$(dirname "$log")"
  echo "fuzz.sh: $h for $SECONDS_EACH s (log: $log)"
  status=0
  TMPDIR="$WORK" "$FUZZ/fuzz_$h" -max_total_time="$SECONDS_EACH" -timeout=1 \
    -rss_limit_mb="$RSS_MB" -print_final_stats=1 -artifact_prefix="$findings/" \
    "$corpus" "$SEEDS/$h" >"$log" 2>&1 || status=$?
  executed=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  last=$(grep -a -E '^#[0-9]+' "$log" | tail -1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  saved=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -1)
  if [ "$status" -ne 0 ] || [ -n "$saved" ]; then
    found=1
    reason=$(grep -a -m1 -E '==curious-fuzz== FINDING|ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:|ALARM: working on the last Unit' "$log" || true)
    echo "fuzz.sh: FINDING in harness $h (exit $status): ${reason:0:400}" >&2
    echo "fuzz.sh:   log: $log" >&2
    echo "fuzz.sh:   input: ${saved:-none saved; see $log}" >&2
    echo "fuzz.sh:   replay: $FUZZ/fuzz_$h ${saved:-INPUT}" >&2
    summary+=("$h: FINDING, input ${saved:-(none saved)}")
  else
    summary+=("$h: executed ${executed:-?} inputs, cov ${cov:-?}, ft ${ft:-?}, no findings")
  fi
done

echo "fuzz.sh: $SECONDS_EACH s per harness"
for line in "${summary[@]}"; do echo "  $line"; done
exit "$found"
