#!/usr/bin/env bash
# The cost of one curious decision against the state-action count (issue 15): `curious
# bench-agent` for N = 10^3, 10^4, 10^5, 279 936 (the 3^7 arm, k 128) and 10^6 with the
# incremental solver, and the full solver's decisions up to 10^5 (beyond, a decision is a
# full solve, which full_solve_ms already gives). One JSON object a line into
# OUT_DIR/agent_bench.jsonl, the curve into OUT_DIR/agent_bench.png. A benchmark: run it on a
# quiet machine. SIZES and FULL_SIZES replace the state-action counts of each solver (the
# test gives tiny ones).
#   bash scripts/agent_bench_curve.sh [BUILD_DIR] [OUT_DIR] ["SIZES"] ["FULL_SIZES"]
set -euo pipefail
build=${1:-build}
out=${2:-runs/agent-bench}
sizes=${3:-1000 10000 100000 279936 1000000}
full_sizes=${4:-1000 10000 100000}
for n in $sizes $full_sizes; do
  [[ $n =~ ^[1-9][0-9]*$ ]] || { echo "agent_bench_curve: '$n' is not a state-action count" >&2; exit 2; }
done
[ -x "$build/curious" ] || { echo "agent_bench_curve: no $build/curious (BUILD_DIR)" >&2; exit 2; }
mkdir -p "$out"
# PLOT_ONLY=1 draws the curve of the measurements already in OUT_DIR.
if [ "${PLOT_ONLY:-0}" != 1 ]; then
: >"$out/agent_bench.jsonl"
for n in $sizes; do
  decisions=$((n < 300000 ? n + n / 5 : 300000))  # from the start through (most of) coverage
  "$build/curious" bench-agent --state-actions "$n" --decisions "$decisions" | tr -d '\n' >>"$out/agent_bench.jsonl"
  echo >>"$out/agent_bench.jsonl"
done
for n in $full_sizes; do
  "$build/curious" bench-agent --state-actions "$n" --decisions 300 --solver full | tr -d '\n' \
    >>"$out/agent_bench.jsonl"
  echo >>"$out/agent_bench.jsonl"
done
fi
/usr/bin/python3 - "$out" <<'PY'
import json, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
out = sys.argv[1]
rows = [json.loads(line) for line in open(f"{out}/agent_bench.jsonl") if line.strip()]
inc = [r for r in rows if r["solver"] == "incremental"]
full = [r for r in rows if r["solver"] == "full"]
fig, ax = plt.subplots(figsize=(5, 3.4))
n = [r["state_actions"] for r in inc]
ax.loglog(n, [r["decision_ms_median"] for r in inc], "o-", label="decision, incremental (median)")
ax.loglog(n, [r["decision_ms_p90"] for r in inc], "o:", color="C0", alpha=0.6,
          label="decision, incremental (90th percentile)")
ax.loglog(n, [r["decision_ms_mean"] for r in inc], "o--", color="C3", alpha=0.8,
          label="decision, incremental (mean)")
ax.loglog(n, [r["full_solve_ms"] for r in inc], "s-", color="C1", label="one full solve")
ax.loglog([r["state_actions"] for r in full], [r["decision_ms_median"] for r in full], "^--",
          color="C2", label="decision, full solver (median)")
ax.set_xlabel("state-actions")
ax.set_ylabel("ms")
ax.legend(fontsize=7)
ax.grid(True, which="both", lw=0.3)
fig.tight_layout()
fig.savefig(f"{out}/agent_bench.png", dpi=150)
for r in rows:
    print(f"{r['solver']:12s} N={r['state_actions']:8d} ({r['states']} x {r['k']}): decision "
          f"median {r['decision_ms_median']:.4f} ms, p90 {r['decision_ms_p90']:.4f} ms, "
          f"mean {r['decision_ms_mean']:.4f} ms, max {r['decision_ms_max']:.1f} ms, "
          f"full solve {r['full_solve_ms']:.2f} ms, {r['bytes_per_state_action']:.1f} B/sa heap, "
          f"{r['rss_bytes_per_state_action']:.1f} B/sa resident")
PY
