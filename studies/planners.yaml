# Does the learned model plan around unpredictable regions (paper section 3.2.1, issue 13)?
# The curious agent explores the worlds where such regions exist (the table, where the torso
# wanders while the right arm is planned; the single arm with a box that moves on its own),
# then each model's planners are compared on the same start/goal pairs.
# Was scripts/planner_study.sh, which compared the planners on every model of a world at
# once; here each run compares its own model (RUN/compare-planners/planners.json).
#   build/curious study studies/planners.yaml --out runs/planners --jobs 2
name: planners
seeds: 1-3
axes:
  experiment: [table, moving-box]
set:
  explorer: curious
  transitions: 18000
steps:
  - compare-planners: {agent: right_arm, trials: 100, seed: 1, off-plan-costs: "0.3,1,3,10"}
