# The flat baseline of issue 31's comparison: one agent over the torso's and the right
# arm's seven joints together (a 3^7 lattice, 2187 states, k = 2n = 14 as the k study
# recommends, the incremental solver for its 30 618 state-actions), beside the left arm, at
# the work table. Its actions move torso and arm at once; it plans whole-body reaches with
# its own model (`curious plan --target-hand`), where the parent of
# experiments/icub-table-hierarchy.yaml composes two children's. Every key:
# docs/spec-format.md.
name: table-flat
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
parts:
  body: [torso_pitch, torso_roll, torso_yaw, r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw,
         r_elbow, r_wrist_prosup, r_wrist_pitch, r_wrist_yaw]
  left_arm: [l_shoulder_pitch, l_shoulder_roll, l_shoulder_yaw, l_elbow, l_wrist_prosup,
             l_wrist_pitch, l_wrist_yaw]
agents:
  body:
    part: body
    joints: [torso_pitch, torso_roll, torso_yaw, r_shoulder_pitch, r_shoulder_roll,
             r_shoulder_yaw, r_elbow]
    k: 14
  left_arm:
    part: left_arm
    joints: [l_shoulder_pitch, l_shoulder_roll, l_shoulder_yaw, l_elbow]
explorer:
  kind: curious
  solver: incremental
transitions: 4000
seed: 1
schedule: lockstep
events:
  - {name: near_table, agent: body, bodies: [right_hand, table], distance_m: 0.02}
  - {name: near_table, agent: left_arm, bodies: [left_hand, table], distance_m: 0.02}
