# One curious agent on the right arm of MuJoCo's humanoid (its shoulder1, shoulder2 and
# elbow on the 25/50/75 % lattice: 27 states, 8 actions each). The robot is Debian's
# libmujoco-samples model read as shipped, its root fixed; the reactive layer keeps the arm
# off the rest of its body. Replacing right_ by left_ throughout gives the left arm.
# Every key: docs/spec-format.md.
name: humanoid-arm
robot: mujoco-humanoid
scene:
  name: alone
agents:
  right_arm:
    part: right_arm
    joints: [right_shoulder1, right_shoulder2, right_elbow]
    lattice: [0.25, 0.5, 0.75]
    ties: random
explorer:
  kind: curious
transitions: 4000
seed: 1
