# The paper's second experiment (section 3.2): three curious agents at once, the torso
# (3-D lattice, 27 states) and both arms (4-D, 81 states each), the iCub at a work table.
# Each agent makes its own number of transitions; with the lockstep schedule all start
# their actions together, as the original program did. The events count the transitions
# during which a hand came within 2 cm of the table. `curious explore --experiment table`
# runs this file. Every key: docs/spec-format.md.
name: table
robot: icub
scene:
  name: table
  add:
    - file: ../scenes/table.xml
# At the zero pose the hands hang at the table's front edge, inside the collision
# envelope, and the fields would start by pushing the torso back and forth. Start with the
# forearms raised instead: every body at least 2 cm from the table.
initial_positions_deg:
  r_shoulder_pitch: -20
  r_shoulder_roll: 30
  r_elbow: 60
  l_shoulder_pitch: -20
  l_shoulder_roll: 30
  l_elbow: 60
agents:
  torso:
    part: torso
    joints: [torso_pitch, torso_roll, torso_yaw]
  left_arm:
    part: left_arm
    joints: [l_shoulder_pitch, l_shoulder_roll, l_shoulder_yaw, l_elbow]
  right_arm:
    part: right_arm
    joints: [r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw, r_elbow]
explorer:
  kind: curious
transitions: 4000
seed: 1
schedule: lockstep
# Planners tried in this world with a disturbance (curious plan --disturb torso,
# compare-planners) have the torso move between random neighbouring states meanwhile.
disturbance: torso
events:
  - {name: near_table, agent: left_arm, bodies: [left_hand, table], distance_m: 0.02}
  - {name: near_table, agent: right_arm, bodies: [right_hand, table], distance_m: 0.02}
