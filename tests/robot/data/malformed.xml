<mujoco model="broken">
  <worldbody>
    <body name="x">
