# The paper's first experiment (section 3.1): one curious agent learns the iCub's right
# arm, its shoulder pitch, roll, yaw and elbow on the 25/50/75 % lattice (81 states, 16
# actions each), the wrist held. `curious explore --experiment single-arm` runs this file.
# Every key: docs/spec-format.md.
name: single-arm
robot: icub
scene:
  name: alone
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
