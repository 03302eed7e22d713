<!-- A one-joint pendulum whose motor has gear 10 and controls within +-1: a torque limit
     of 10 N m, as MuJoCo's own models write their motors (the humanoid: gear 20-120).
     Held horizontal, gravity loads it with 0.5 kg * 9.81 m/s^2 * 0.5 m = 2.45 N m. -->
<mujoco model="geared_pendulum">
  <compiler angle="degree"/>
  <option timestep="0.002"/>
  <worldbody>
    <body name="link" pos="0 0 1">
      <joint name="hinge" type="hinge" axis="0 1 0" range="-120 120" limited="true"
             damping="0.5" armature="0.01"/>
      <geom name="link_geom" type="capsule" fromto="0 0 0 1 0 0" size="0.01" mass="0.5"
            contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="hinge" joint="hinge" gear="10" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
