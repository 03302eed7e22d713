<!-- A box that moves on its own in front of the iCub's right arm (a scene fragment,
     docs/spec-format.md; its motion is the spec's scene.moving, experiments/icub-moving-box.yaml).
     Its first place is 40 cm ahead of its second, out of the arm's reach; its second is
     centred where the right hand is at the middle of the arm's lattice (every learned
     joint at 50 %: the hand's DH point at -0.264 0.305 0.232 in the root frame, which
     faces -x), the one place paths through the lattice's middle pass.
     Its size is what makes that place unpredictable for the arm's states at all: held
     there, cubes of half-width 4, 7, 10 and 13 cm deflected 4, 6, 9 and 43 of 300
     transitions to another state than their goal (alone: 2). The lattice's states are
     large, so a small box only stops the arm inside the state it was going to. The 13 cm
     one is used, chosen by that count before any planner was tried on it.
     tests/robot/model_test.cc checks the places.
     A mocap body, so physics moves it as told and the arm cannot push it away.
     Collision bits as the table's: contype 8 (environment), conaffinity 7 (torso, arms). -->
<mujoco>
  <worldbody>
    <body name="moving_box" mocap="true" pos="-0.664 0.305 0.232">
      <geom name="moving_box_geom" type="box" size="0.13 0.13 0.13" contype="8" conaffinity="7" rgba="0.25 0.45 0.75 1"/>
    </body>
  </worldbody>
</mujoco>
