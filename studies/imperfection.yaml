# How repeatable the robot must be for curiosity's interest (docs/results.md, "Sensitivity
# to the robot's repeatability"): curious on the single arm for 4000 transitions with the
# hardware's imperfections scaled by 0, 1 and 3, over five seeds.
# Was `scripts/single_arm_study.sh --explorers curious --imperfection "0 3" --seeds 5`.
#   build/curious study studies/imperfection.yaml --out runs/imperfection --jobs 2
name: imperfection
experiment: single-arm
seeds: 1-5
axes:
  imperfection: [0, 1, 3]
set:
  explorer: curious
  transitions: 4000
stats:
  - name: study
    script: study_stats.py
    args: [single-arm, --json, "{stats}/study.json", "{run_dirs}"]
  - name: interest
    script: interest.py
    args: [--aggregate, --json, "{stats}/interest.json", "{run_dirs}"]
