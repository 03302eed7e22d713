# The single-arm comparison of explorers on MuJoCo's humanoid arm (its own spec): curious
# for 4000 transitions, least-tried and random until every state-action has been tried (at
# most 20 000 transitions), over ten seeds; then first full coverage per explorer.
# Was scripts/single_arm_study.sh --spec experiments/mujoco-humanoid-arm.yaml. Run it:
#   build/curious study studies/humanoid.yaml --out runs/humanoid --jobs 2
name: humanoid
spec: ../experiments/mujoco-humanoid-arm.yaml
seeds: 1-10
cases:
  - name: curious
    set: {explorer: curious, transitions: 20000, until_covered: true}
  - name: least-tried
    set: {explorer: least-tried, transitions: 20000, until_covered: true}
  - name: random
    set: {explorer: random, transitions: 20000, until_covered: true}
stats:
  - name: study
    script: study_stats.py
    args: [single-arm, --cap, 20000, --experiment, humanoid-arm, --json, "{stats}/study.json", "{run_dirs}"]
  - name: figures
    script: report.py
    args: ["{run_dirs}", --out, "{stats}/figures"]
