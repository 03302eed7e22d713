# How well is the model learned (issue 29, docs/results.md "How well is the model
# learned?")? Every explorer the literature compares, on the single arm at imperfection 1
# and 3, ten seeds each, judged by the missing information against an oracle of each world:
# Σ KL(oracle(s,a) ‖ the run's estimate from its real tries), every 20 transitions.
#
# The oracles: one per imperfection (group_by), each 1664 (state, goal) entries x 20 tries
# from resting poses of a 2000-transition random reference run. Cost, measured on the shared
# 2-core machine (docs/oracle-format.md): the reference and states 0-2 (1180 tries) took 41 s
# of one core, so an oracle (33 280 tries) is at most about 20 minutes of one core, the two
# at most 40. Each oracle is its own manifest line, resumable state by state (`curious
# oracle`); a run that reaches its missing-information step first waits for it.
#
# Transitions: the missing information falls to 50 % of its initial value once every
# state-action has a few tries and to 10 % near 15 tries each, but 1 % asks ~180 tries of
# every one of the 1296 state-actions (a deterministic action's term is ln(1 + 8.1/n)
# with the add-0.1 prior over 81 states), far beyond any run here: 20 000 transitions
# reach 10 % for the better explorers and leave 1 % unreached, reported as "never".
#   build/curious study studies/model-accuracy.yaml --out runs/model-accuracy --jobs 2
name: model-accuracy
experiment: single-arm
seeds: 1-10
axes:
  imperfection: [1, 3]
  explorer: [curious, count-bonus, least-tried, pig, pig-greedy, random]
set:
  transitions: 20000
oracle:
  repeats: 20
  seed: 1
  group_by: [imperfection]
steps:
  - missing-information: {every: 20}
after:
  - name: accuracy
    accuracy: {levels: "0.5,0.1,0.01"}
