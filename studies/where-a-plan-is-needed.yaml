# Where a plan is needed (issue 28, item 6): in the two worlds where the direct move was
# sized to fail (experiments/icub-shelf.yaml, icub-panel.yaml: a fixed obstacle present
# during exploration, the right arm on a 4^4 lattice with k = 8; docs/design-notes.md,
# "Scenes where the direct move fails"), do plans through the learned states reach the
# goals the direct move does not? Five exploration seeds per scene; each model gets its own
# pairs (compare-planners draws model i's pairs from seed 1 + i), at least 3 actions apart,
# and every planner runs on the same pairs: the direct move, graph, mdp with no off-plan
# cost and with the knob, PRM and OMPL's RRTConnect (rrt-connect, MoveIt's default, 5 s a
# query). PRM and RRTConnect are given the scene's true geometry (their validity check is
# the reactive layer's geometric model, the world as measured at each query): they know
# what the learner had to find out.
# The stats: each planner against the direct move on the same pairs (McNemar's exact test
# within each model, and pooled over the models without counting a pair twice;
# DIR/stats/planner-tests.out, a Markdown table, and .json), and success against query
# distance per scene (DIR/stats/success-distance.png, .json).
# Its figures: docs/results.md, "Where a plan is needed" (24 min on the 2-core machine).
# Not in it yet: the moving-box scenario. 12000 transitions and a 5^4 lattice were tried on
# single seeds and changed little (docs/design-notes.md, "Why the plans did not go round").
# Run it:
#   build/curious study studies/where-a-plan-is-needed.yaml --out runs/where-a-plan --jobs 2
name: where-a-plan-is-needed
seeds: 1-5
axes:
  experiment: [shelf, panel]
set:
  explorer: curious
  transitions: 4000
after:
  - name: planners
    group_by: [experiment]
    compare-planners:
      agent: right_arm
      planners: "direct,graph,mdp,prm,rrt-connect"
      min-distance: 3
      trials: 40
      seed: 1
      tolerance: 5
      off-plan-costs: "0.3,1,3"
stats:
  - name: planner-tests
    script: planner_tests.py
    args: ["{after}/planners-shelf/planners.json", "{after}/planners-panel/planners.json",
           --json, "{stats}/planner-tests.json"]
  - name: success-distance
    script: plot_success_distance.py
    args: ["{stats}/success-distance.png", "{after}/planners-shelf/planners.json",
           "{after}/planners-panel/planners.json", --json, "{stats}/success-distance.json"]
