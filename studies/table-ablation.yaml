# Issue 30's ablation at the work table: whose curiosity brings the hands to the table, and
# does the interest come and go? Three agents (torso and both arms) for 18 000 transitions
# each, in lockstep, under six conditions: all curious; all random; a curious torso with
# random arms; a random torso with curious arms; all least-tried; all count-bonus. The two
# compared most run on seeds 1-10, the others on 1-5 (the runner resumes a stopped study,
# so it may be run in several sittings). Then each arm's and both arms' near-table share
# against all random, and the time course of interest (scripts/table_ablation.py); and
# Figure 10 again (scripts/table_spikes.py).
# Run it:
#   build/curious study studies/table-ablation.yaml --out runs/table-ablation --jobs 2
name: table-ablation
experiment: table
seeds: 1-5
set:
  transitions: 18000
  schedule: lockstep
cases:
  - name: all-curious
    seeds: 1-10
    set: {explorer: curious}
  - name: all-random
    seeds: 1-10
    set: {explorer: random}
  - name: curious-torso
    set: {explorer: random, agents.torso.explorer.kind: curious}
  - name: curious-arms
    set: {explorer: curious, agents.torso.explorer.kind: random}
  - name: all-least-tried
    set: {explorer: least-tried}
  - name: all-count-bonus
    set: {explorer: count-bonus}
stats:
  - name: ablation
    script: table_ablation.py
    args: [--json, "{stats}/ablation.json", --markdown, "{stats}/ablation.md", --figure,
           "{stats}/time-course.png", "{run_dirs}"]
  # The paper's Figure 10 again: which state-actions each learner tries most, and whether
  # they are the table-touching ones; the figure is the first run's (all curious, seed 1).
  - name: spikes
    script: table_spikes.py
    args: [--json, "{stats}/spikes.json", --markdown, "{stats}/spikes.md", --figure,
           "{stats}/figure10.png", "{run_dirs}"]
