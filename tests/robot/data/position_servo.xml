<!-- A hinge driven by a <position> actuator: not a torque motor, refused by SimRobot. -->
<mujoco model="position_servo">
  <compiler angle="degree"/>
  <worldbody>
    <body name="link" pos="0 0 1">
      <joint name="hinge" type="hinge" axis="0 1 0" range="-90 90" limited="true"/>
      <geom type="capsule" fromto="0 0 0 0.5 0 0" size="0.02" mass="0.2"/>
    </body>
  </worldbody>
  <actuator>
    <position name="hinge" joint="hinge" kp="50" ctrllimited="true" ctrlrange="-1.5 1.5"/>
  </actuator>
</mujoco>
