# Growing the state space (issue 16): for each world (the single arm alone; the table, its
# right arm compared) and each seed, three state spaces of the right arm explored for the
# same robot time (3 hours): the paper's 3^4 lattice, a finer 4^4 lattice, and the 3^4
# lattice growing; then every model plans to the same random valid targets (RUN/plan.json);
# then scripts/growth_study_stats.py's tables (stats/growth.out) and figures (stats/*.png),
# the state spaces read from each run's spec.yaml. Run it:
#   build/curious study studies/growth.yaml --out runs/growth --jobs 2
name: growth
seeds: 1-3
cases:
  - name: fixed3
  - name: fixed4
    set: {agents.right_arm.lattice: [0.2, 0.4, 0.6, 0.8]}
  - name: grown
    set: {agents.right_arm.grow: true}
axes:
  experiment: [single-arm, table]
set:
  robot_seconds: 10800
  transitions: 1000000
steps:
  - plan: {agent: right_arm, target: random, trials: 50, seed: 101}
stats:
  - name: growth
    script: growth_study_stats.py
    args: ["{stats}", "{run_dirs}"]
