# Growth where a lattice is blind (issue 28, item 5): in the two worlds where the direct
# move fails (experiments/icub-shelf.yaml, icub-panel.yaml; the right arm, k = 8), does a
# grown state space reach targets in the compartment or behind the panel that a fixed
# lattice cannot, at equal robot time? Three state spaces of the right arm, each explored by
# curious for 3 hours of robot time: the scenes' 4^4 lattice, a finer 5^4 one (what a user
# would try first), and the 4^4 lattice growing (agents.right_arm.grow: the defaults, at
# most twice the initial states; emptied states retired, docs/design-notes.md "Growing the
# state space"). Every model then plans (`plan --target random`, mdp, closed loop) to the
# same 60 random valid targets from the same starts (seed 101): the targets depend on the
# world and the seed only, so every state space meets the same trials, and each trial's
# direct move (the attractor on the target from the same start, no model) is the same for
# all three. The targets the direct move misses are the ones behind the obstacle: the stats
# report those apart, and each space against the 4^4 lattice on the same trials (McNemar).
# Run it:
#   build/curious study studies/growth-scenes.yaml --out runs/growth-scenes --jobs 2
name: growth-scenes
seeds: 1-5
cases:
  - name: fixed4
  - name: fixed5
    set: {agents.right_arm.lattice: [0.1667, 0.3333, 0.5, 0.6667, 0.8333]}
  - name: grown
    set: {agents.right_arm.grow: true}
axes:
  experiment: [shelf, panel]
set:
  explorer: curious
  robot_seconds: 10800
  transitions: 1000000
steps:
  - plan: {agent: right_arm, target: random, trials: 60, seed: 101}
stats:
  - name: growth
    script: growth_study_stats.py
    args: ["{stats}", "{run_dirs}"]
