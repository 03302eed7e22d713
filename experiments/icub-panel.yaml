# Where a plan is needed (issue 28): the right arm alone, as in the moving-box world, with a
# fixed panel across its reach, lipped along its top and bottom edges (scenes/panel.xml),
# present from the first transition so that the model learns it. The reactive layer sees
# the panel through its envelopes, as it sees the table.
# The lattice is 4^4 with k = 2n = 8, not the paper's 3^4: with 3^4 a move that comes to
# rest against the panel still ends inside its goal's large region, so the direct move
# "reached" 36 of 40 goal states. Sized before any planner but the direct move was judged,
# by the direct move's failures on 40 pairs of goal states visited during exploration, at
# least 3 actions apart (seed 1, 4000 transitions; compare-planners --planners
# direct,graph --min-distance 3 --trials 40 --seed 1; docs/design-notes.md, "Scenes where
# the direct move fails"):
#   3^4, k 16: direct fails 4/40 goal states (23/40 not within 5 degrees of the goal);
#   4^4, k 8:  direct fails 11/40 goal states (29/40 not within 5 degrees): this file,
#              short of the 30 % aimed at for goal states, above it within tolerance;
#   4^4, k 8, lips 14 cm and panel 40 cm wide: 6/39; with a wing at the outer end: 11/40.
# The events count the transitions during which the right hand came within 2 cm of the
# panel. `curious explore --experiment panel` runs this file. Every key:
# docs/spec-format.md.
# How the planners fare here, and why they first did no better than the direct move (a
# blocked step retried until the step limit): docs/design-notes.md, "Why the plans did not
# go round".
name: panel
robot: icub
scene:
  name: panel
  add:
    - file: ../scenes/panel.xml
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
  - {name: near_panel, agent: right_arm, bodies: [right_hand, panel], distance_m: 0.02}
