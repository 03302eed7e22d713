# The incremental solver against the full one (docs/results.md, "The incremental solver
# against the full one"): curious on the single arm until every state-action was tried (at
# most 8000 transitions), with each solver, over five seeds.
#   build/curious study studies/solver.yaml --out runs/solver --jobs 2
name: solver
experiment: single-arm
seeds: 1-5
axes:
  explorer.solver: [full, incremental]
set:
  explorer: curious
  until_covered: true
  transitions: 8000
stats:
  - name: study
    script: study_stats.py
    args: [single-arm, --cap, 8000, --json, "{stats}/study.json", "{run_dirs}"]
