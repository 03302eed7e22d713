#!/usr/bin/env bash
# Wall time per transition of curious.Env stepped from Python against the same environment
# stepped from C++, back to back, alternating, REPEATS times each; prints both medians and
# the overhead. The issue's goal: Python at most 10 % slower. A benchmark, not a test.
#   scripts/python_bench.sh [BUILD_DIR] [TRANSITIONS] [REPEATS]
set -euo pipefail
build=${1:-build}
transitions=${2:-1000}
repeats=${3:-5}
root=$(cd "$(dirname "$0")/.." && pwd)
[ -x "$build/bench/environment_bench" ] ||
  { echo "python_bench: no $build/bench/environment_bench (BUILD_DIR)" >&2; exit 2; }
[[ $transitions =~ ^[1-9][0-9]*$ && $repeats =~ ^[1-9][0-9]*$ ]] ||
  { echo "python_bench: TRANSITIONS '$transitions' and REPEATS '$repeats' must be whole numbers >= 1" >&2; exit 2; }
cpp=() py=()
for ((i = 0; i < repeats; i++)); do
  read -r c c_check < <("$build/bench/environment_bench" single-arm "$transitions" 1)
  read -r p p_check < <(PYTHONPATH="$build/python" /usr/bin/python3 "$root/bench/python_env_bench.py" \
    single-arm "$transitions" 1)
  if [ "$c_check" != "$p_check" ]; then
    echo "python_bench: C++ and Python made different transitions ($c_check, $p_check)" >&2
    exit 1
  fi
  cpp+=("$c") py+=("$p")
done
/usr/bin/python3 - "${cpp[*]}" "${py[*]}" <<'PY'
import statistics, sys
cpp = [float(x) for x in sys.argv[1].split()]
py = [float(x) for x in sys.argv[2].split()]
c, p = statistics.median(cpp), statistics.median(py)
print(f"C++ loop:    median {c * 1e3:.3f} ms per transition  ({', '.join(f'{x * 1e3:.3f}' for x in cpp)})")
print(f"Python Env:  median {p * 1e3:.3f} ms per transition  ({', '.join(f'{x * 1e3:.3f}' for x in py)})")
print(f"overhead: {100 * (p / c - 1):+.1f} %")
PY
