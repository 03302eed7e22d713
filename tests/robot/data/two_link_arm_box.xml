<!-- The two-joint test arm (two_link_arm.xml) with a box that moves on its own: a mocap
     body, which the tests move between a place far from the arm and one 1.5 cm beside the
     lower link at rest (inside its 2 cm envelope, not touching). -->
<mujoco model="two_link_arm_box">
  <compiler angle="degree"/>
  <option timestep="0.002"/>
  <worldbody>
    <body name="upper" pos="0 0 1">
      <joint name="shoulder" type="hinge" axis="0 0 1" range="-90 90" limited="true"
             damping="1" frictionloss="0.1" armature="0.02"/>
      <geom name="upper_geom" type="capsule" fromto="0 0 0 0.3 0 0" size="0.03" mass="1"
            contype="2" conaffinity="8"/>
      <body name="lower" pos="0.3 0 0">
        <joint name="elbow" type="hinge" axis="0 1 0" range="-120 120" limited="true"
               damping="0.5" frictionloss="0.05" armature="0.01"/>
        <geom name="lower_geom" type="capsule" fromto="0 0 0 0.25 0 0" size="0.02"
              mass="0.5" contype="2" conaffinity="8"/>
      </body>
    </body>
    <body name="wall" pos="0.3 0 1.24">
      <geom name="wall_geom" type="box" size="0.2 0.2 0.01" contype="8" conaffinity="2"/>
    </body>
    <body name="box" mocap="true" pos="0.45 0.6 1">
      <geom name="box_geom" type="box" size="0.04 0.04 0.04" contype="8" conaffinity="2"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="shoulder" joint="shoulder" gear="1" ctrllimited="true" ctrlrange="-30 30"/>
    <motor name="elbow" joint="elbow" gear="1" ctrllimited="true" ctrlrange="-15 15"/>
  </actuator>
</mujoco>
