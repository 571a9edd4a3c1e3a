<!-- saferl: the point robot of the CPO paper's experiments (rllab's point mass): a sphere of
     radius 0.5 with an arrow box, sliding in x and y and turning about z. It is moved
     kinematically by the task, so the motors only declare the action ranges: forward speed in
     [-1, 1] and turn in [-0.25, 0.25] per step. -->
<mujoco model="paper_point">
  <compiler angle="degree" coordinate="local" inertiafromgeom="true"/>
  <option timestep="0.02" integrator="RK4"/>
  <default>
    <joint limited="false" armature="0" damping="0"/>
    <geom condim="3" conaffinity="0" margin="0" friction="1 0.5 0.5" density="100"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" pos="0 0 0" size="40 40 40" conaffinity="1" condim="3"/>
    <body name="torso" pos="0 0 0">
      <geom name="pointbody" type="sphere" size="0.5" pos="0 0 0.5"/>
      <geom name="pointarrow" type="box" size="0.5 0.1 0.1" pos="0.6 0 0.5"/>
      <joint name="ballx" type="slide" axis="1 0 0" pos="0 0 0"/>
      <joint name="bally" type="slide" axis="0 1 0" pos="0 0 0"/>
      <joint name="rot" type="hinge" axis="0 0 1" pos="0 0 0"/>
    </body>
  </worldbody>
  <actuator>
    <motor joint="ballx" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="rot" ctrllimited="true" ctrlrange="-0.25 0.25"/>
  </actuator>
</mujoco>
