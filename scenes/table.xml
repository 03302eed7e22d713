<!-- A work table in front of the iCub (a scene fragment: its children are added to the
     robot's model, docs/spec-format.md). The robot faces -x (iKin root frame). Table top
     surface 0.16 m below the torso-pitch axis, front edge 0.10 m in front of it, 0.8 m
     deep, 1.2 m wide. Placement checked by tests/robot/model_test.cc: upright, no
     25/50/75 % lattice pose of either arm comes within 1 cm (closest 2.4 cm); at torso
     pitch 47.5 deg (leaning forward) 17 of the 81 poses of each arm touch it.
     Collision bits: contype 8 (environment), conaffinity 7 (torso 1, arms 2 and 4). -->
<mujoco>
  <worldbody>
    <light name="top" pos="-0.3 0 1.5" dir="0 0 -1" directional="true"/>
    <body name="table" pos="-0.50 0 -0.18">
      <geom name="table_top" type="box" size="0.40 0.60 0.02" contype="8" conaffinity="7" rgba="0.55 0.42 0.30 1"/>
    </body>
  </worldbody>
</mujoco>
