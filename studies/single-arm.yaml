# The paper's comparison of explorers on the single arm (section 3.1, Figures 4-5): curious
# for 4000 transitions, least-tried and random until every state-action has been tried (at
# most 20 000 transitions), over ten seeds; then first full coverage per explorer.
# Was scripts/single_arm_study.sh. Run it:
#   build/curious study studies/single-arm.yaml --out runs/single-arm --jobs 2
name: single-arm
experiment: single-arm
seeds: 1-10
cases:
  - name: curious
    set: {explorer: curious, transitions: 4000}
  - name: least-tried
    set: {explorer: least-tried, transitions: 20000, until_covered: true}
  - name: random
    set: {explorer: random, transitions: 20000, until_covered: true}
stats:
  - name: study
    script: study_stats.py
    args: [single-arm, --cap, 20000, --json, "{stats}/study.json", "{run_dirs}"]
  - name: interest
    script: interest.py
    args: [--aggregate, --json, "{stats}/interest.json", "{run_dirs}"]
  - name: figures
    script: report.py
    args: ["{run_dirs}", --out, "{stats}/figures"]
  - name: figures-seed1
    script: report.py
    args: ["{runs}/curious-seed1", --out, "{stats}/figures-seed1"]
