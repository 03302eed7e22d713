<mujoco model="no_motor">
  <compiler angle="degree"/>
  <worldbody>
    <body name="link">
      <joint name="lonely" type="hinge" axis="0 1 0" range="-90 90" limited="true"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.03" mass="1"/>
    </body>
  </worldbody>
</mujoco>
