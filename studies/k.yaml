# Connectivity (paper section 4.1, issue 15): the single arm's curious agent with k actions
# per state, until every state-action was tried (at most 8000 transitions); then the learned
# model as a planner on the same start/goal pairs for every run (RUN/plan.json); then
# scripts/k_study_stats.py's table per k (stats/k.out), k and seed read from each run's
# summary. Run it:
#   build/curious study studies/k.yaml --out runs/k --jobs 2
name: k
experiment: single-arm
seeds: 1-5
axes:
  agents.*.k: [2n, 12, 2^n]
set:
  explorer: curious
  until_covered: true
  transitions: 8000
steps:
  - plan: {trials: 30, seed: 1}
stats:
  - name: k
    script: k_study_stats.py
    args: ["{run_dirs}"]
