<!-- A box that moves on its own in front of the iCub's right arm (a scene fragment,
     docs/spec-format.md; its motion is the spec's scene.moving, experiments/icub-moving-box.yaml).
     Its first place is 40 cm ahead of the arm's reach; its second is where the right hand
     is at the middle of the arm's lattice (every learned joint at 50 %: the hand's DH
     point at -0.264 0.305 0.232 in the root frame, which faces -x), chosen as the one
     place every path through the lattice's middle passes, not after any trial of planners.
     An 8 cm cube: the size of a small carton. tests/robot/model_test.cc checks the places.
     A mocap body, so physics moves it as told and the arm cannot push it away.
     Collision bits as the table's: contype 8 (environment), conaffinity 7 (torso, arms). -->
<mujoco>
  <worldbody>
    <body name="moving_box" mocap="true" pos="-0.664 0.305 0.232">
      <geom name="moving_box_geom" type="box" size="0.04 0.04 0.04" contype="8" conaffinity="7" rgba="0.25 0.45 0.75 1"/>
    </body>
  </worldbody>
</mujoco>
