# The single-arm comparison on the most even state graph (docs/results.md, "The state graph
# alone: four tie rules"): curious for 4000 transitions and least-tried until covered, with
# ties broken `balanced`, over five seeds; then first full coverage and the interest check.
# Was `scripts/single_arm_study.sh --explorers "curious least-tried" --ties balanced --seeds 5`.
#   build/curious study studies/tie-rules.yaml --out runs/tie-rules --jobs 2
name: tie-rules
experiment: single-arm
seeds: 1-5
cases:
  - name: curious
    set: {explorer: curious, transitions: 4000}
  - name: least-tried
    set: {explorer: least-tried, transitions: 20000, until_covered: true}
axes:
  agents.right_arm.ties: [balanced]
stats:
  - name: study
    script: study_stats.py
    args: [single-arm, --cap, 20000, --json, "{stats}/study.json", "{run_dirs}"]
  - name: interest
    script: interest.py
    args: [--aggregate, --json, "{stats}/interest.json", "{run_dirs}"]
