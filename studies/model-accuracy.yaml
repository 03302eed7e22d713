# How well is the model learned (issue 29, docs/results.md "How well is the model
# learned?")? Every explorer the literature compares, on the single arm at imperfection 1
# and 3, ten seeds each, judged by the missing information against an oracle of each world:
# Σ KL(oracle(s,a) ‖ the run's estimate from its real tries), every 20 transitions.
#
# The oracles: one per imperfection (group_by), each 1664 (state, goal) entries x 20 tries
# from resting poses of a 2000-transition random reference run. Cost, measured for
# imperfection 1 on the shared 2-core machine (docs/oracle-format.md): 11 minutes of one
# core (662 s: the reference and all 33 280 tries; 40 min of wall time in two shards beside
# other jobs), so the two oracles are about 22 minutes of one core. Each oracle is its own
# manifest line, resumable state by state (`curious oracle`); a run that reaches its
# missing-information step first waits for it. A run: pig's 20 000 transitions took 3.5
# minutes of one core, so the 120 runs are about 10 hours of one core.
#
# Transitions, measured on one seed (pig, seed 1, imperfection 1, against that oracle;
# docs/results.md): 50 % of the initial missing information after 1460 transitions, 10 %
# after 19 940. 1 % is out of reach: a certain outcome tried n times keeps ln(1 + 8/(n+0.1))
# nats under the add-0.1 prior over 81 states, so 1 % asks ~180 tries of each of the 1296
# state-actions, ~230 000 transitions a run. 30 000 transitions let the better explorers
# reach 10 % with room to spare; 1 % is reported as "never" with its count of seeds.
#   build/curious study studies/model-accuracy.yaml --out runs/model-accuracy --jobs 2
name: model-accuracy
experiment: single-arm
seeds: 1-10
axes:
  imperfection: [1, 3]
  explorer: [curious, count-bonus, least-tried, pig, pig-greedy, random]
set:
  transitions: 30000
oracle:
  repeats: 20
  seed: 1
  group_by: [imperfection]
steps:
  - missing-information: {every: 20}
after:
  - name: accuracy
    accuracy: {levels: "0.5,0.1,0.01"}
