# The single arm of the paper's first experiment with an obstacle its state does not
# include (issue 13): a box (a 26 cm cube, scenes/moving_box.xml says why that size) moves
# on its own between a place out of the right arm's reach and the middle of its workspace, waiting at each for a random time (exponential, mean
# 20 s of robot time, about eight of the arm's actions), travelling between them at
# 0.2 m/s. The reactive layer sees the box through its envelopes, where the robot's
# perception reports it, as it sees the table. Actions into the middle of the lattice
# then end where they were meant to only while the box is away: an unpredictable region
# for the learned model, and a place a roadmap built once cannot know about. The events
# count the transitions during which the right hand came within 2 cm of the box.
# `curious explore --experiment moving-box` runs this file. Every key: docs/spec-format.md.
name: moving-box
robot: icub
scene:
  name: moving-box
  add:
    - file: ../scenes/moving_box.xml
  moving:
    - body: moving_box
      places_m: [[-0.664, 0.305, 0.232], [-0.264, 0.305, 0.232]]
      mean_dwell_s: 20
      speed_m_s: 0.2
agents:
  right_arm:
    part: right_arm
    joints: [r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw, r_elbow]
    lattice: [0.25, 0.5, 0.75]
    ties: random
explorer:
  kind: curious
  gamma: 0.9
  delta: 0.001
transitions: 4000
seed: 1
events:
  - {name: near_box, agent: right_arm, bodies: [right_hand, moving_box], distance_m: 0.02}
