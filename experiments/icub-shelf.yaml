# Where a plan is needed (issue 28): the right arm alone, as in the moving-box world, with a
# fixed shelf compartment in front of it (scenes/shelf.xml), present from the first
# transition so that the model learns it. The reactive layer sees the shelf through its
# envelopes, as it sees the table.
# The lattice is 4^4 with k = 2n = 8, not the paper's 3^4: with 3^4 a move that comes to
# rest against the shelf still ends inside its goal's large region, so the direct move
# "reached" 37 of 40 goal states. Sized before any planner but the direct move was judged,
# by the direct move's failures on 40 pairs of goal states visited during exploration, at
# least 3 actions apart (seed 1, 4000 transitions; compare-planners --planners
# direct,graph --min-distance 3 --trials 40 --seed 1; docs/design-notes.md, "Scenes where
# the direct move fails"):
#   3^4, k 16: direct fails 3/40 goal states (31/40 not within 5 degrees of the goal);
#   4^4, k 8:  direct fails 20/40 goal states (30/40 not within 5 degrees): this file.
# The events count the transitions during which the right hand came within 2 cm of the
# shelf. `curious explore --experiment shelf` runs this file. Every key:
# docs/spec-format.md.
# How the planners fare here, and why they first did no better than the direct move (a
# blocked step retried until the step limit): docs/design-notes.md, "Why the plans did not
# go round".
name: shelf
robot: icub
scene:
  name: shelf
  add:
    - file: ../scenes/shelf.xml
agents:
  right_arm:
    part: right_arm
    joints: [r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw, r_elbow]
    lattice: [0.2, 0.4, 0.6, 0.8]
    k: 2n
    ties: random
explorer:
  kind: curious
  gamma: 0.9
  delta: 0.001
transitions: 4000
seed: 1
events:
  - {name: near_shelf, agent: right_arm, bodies: [right_hand, shelf], distance_m: 0.02}
