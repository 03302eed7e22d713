# Does the learned model plan around unpredictable regions (paper section 3.2.1, issue 13)?
# The curious agent explores the worlds where such regions exist (the table, where the torso
# wanders while the right arm is planned; the single arm with a box that moves on its own),
# then the planners are compared on every model of a world at once: each model's 100
# start/goal pairs pooled, the tests trial by trial over the pooled pairs. This is the
# comparison docs/results.md reports (runs/planner-study/planners-EXPERIMENT there;
# DIR/after/planners-EXPERIMENT/ here: planners.md, planners.json and the figures).
# The planners: the direct move, mdp (and the knob), graph, PRM and OMPL's RRTConnect
# (rrt-connect, MoveIt's default, 5 s a query); PRM and RRTConnect are told the scene's true
# geometry, which the learner had to find out. Before issue 28 the list was mdp, graph, prm.
# A per-run comparison is left out: it would repeat each model's trials of the pooled one.
# Was scripts/planner_study.sh (its defaults: seeds 1-3, 18 000 transitions, random ties,
# 100 trials, costs 0.3 1 3 10). Run it:
#   build/curious study studies/planners.yaml --out runs/planners --jobs 2
name: planners
seeds: 1-3
axes:
  experiment: [table, moving-box]
set:
  explorer: curious
  transitions: 18000
  agents.*.ties: random
after:
  - name: planners
    group_by: [experiment]
    compare-planners: {agent: right_arm, trials: 100, seed: 1, off-plan-costs: "0.3,1,3,10",
                       planners: "direct,mdp,graph,prm,rrt-connect"}
