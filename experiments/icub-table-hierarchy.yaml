# The table experiment with a parent agent over the torso and the right arm (issue 31; the
# paper's section 4.4; docs/design-notes.md "Hierarchy"). The three children explore as in
# experiments/icub-table.yaml; once the torso and the right arm have each tried every one of
# their state-actions, every lockstep round of the children is followed by one transition of
# the parent, which moves one child while the other holds and learns how the children's
# interesting state-actions (their most tried, above the 95th percentile) turn out in each
# state of the other. `curious explore --experiment table-hierarchy` runs this file. Every
# key: docs/spec-format.md.
name: table-hierarchy
robot: icub
scene:
  name: table
  add:
    - file: ../scenes/table.xml
# As experiments/icub-table.yaml: the forearms raised, clear of the table.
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
hierarchy:
  children: [torso, right_arm]
  interesting: {by: tries, percentile: 95}
  explorer: curious
  hand: right_hand  # what plan --target-hand reaches with
events:
  - {name: near_table, agent: left_arm, bodies: [left_hand, table], distance_m: 0.02}
  - {name: near_table, agent: right_arm, bodies: [right_hand, table], distance_m: 0.02}
