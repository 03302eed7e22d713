# The scale question of the paper's section 4.1 (issue 15): one curious agent learns all
# seven joints of the iCub's right arm, shoulder, elbow and wrist, on the 25/50/75 %
# lattice: 3^7 = 2187 states. With the paper's k = 2^7 = 128 that is 279 936 state-actions;
# the k study on the four-joint arm (docs/results.md) found 2n as good a planner at half
# the coverage time, so this spec takes k = 2n = 14: 30 618 state-actions. The incremental
# solver keeps a decision's value update cheap at this size. Every key: docs/spec-format.md.
name: whole-arm
robot: icub
scene:
  name: alone
agents:
  right_arm:
    part: right_arm
    joints: [r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw, r_elbow, r_wrist_prosup,
             r_wrist_pitch, r_wrist_yaw]
    lattice: [0.25, 0.5, 0.75]
    k: 2n
    ties: random
explorer:
  kind: curious
  gamma: 0.9
  delta: 0.001
  solver: incremental
transitions: 60000
until_covered: true
seed: 1
