<!-- The iCub upper body in front of a work table (the robot faces -x). -->
<mujoco model="icub_table">
  <include file="../icub/icub_upper_body.xml"/>
  <worldbody>
    <light name="top" pos="-0.3 0 1.5" dir="0 0 -1" directional="true"/>
    <body name="table" pos="-0.30 0 -0.10">
      <geom name="table_top" type="box" size="0.20 0.45 0.02" contype="8" conaffinity="7" rgba="0.55 0.42 0.30 1"/>
    </body>
  </worldbody>
</mujoco>
