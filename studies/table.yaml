# The paper's table experiment (section 3.2, Figures 8-10): three agents (torso and both
# arms) at the work table, each for 18 000 transitions, curious against random, over seeds
# and both agent schedules; then each arm's near-table share per explorer.
# Was scripts/table_study.sh. Run it:
#   build/curious study studies/table.yaml --out runs/table --jobs 2
name: table
experiment: table
seeds: 1-5
axes:
  explorer: [curious, random]
  schedule: [lockstep, async]
set:
  transitions: 18000
stats:
  - name: study
    script: study_stats.py
    args: [table, --json, "{stats}/study.json", "{run_dirs}"]
  - name: interest
    script: interest.py
    args: [--aggregate, --json, "{stats}/interest.json", "{run_dirs}"]
  - name: interest-per-run
    script: interest.py
    args: ["{run_dirs}"]
  - name: figures
    script: report.py
    args: ["{run_dirs}", --out, "{stats}/figures"]
  - name: figures-seed1
    script: report.py
    args: ["{runs}/curious-schedule_lockstep-seed1", --out, "{stats}/figures-seed1"]
