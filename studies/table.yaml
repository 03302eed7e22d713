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
