<!-- saferl: Safety-Gymnasium's point robot in its navigation worlds (Goal, Button and Push,
     levels 0-2). The robot and the options are those of the Circle world
     (safety_point_circle.xml). The bodies follow the reference's order (the agent, the free bodies,
     the mocap bodies, the goal, the fixed bodies; the Button task's buttons before the goal), so
     that contacts come in the same order; the generator in navigation_tasks.cpp writes the task's
     bodies in place of the markers. The goal, hazards, pillars and buttons are mocap bodies here
     (kinematic, as the reference's static bodies are): the reference moves them by rebuilding the
     world, we by writing their positions in mjData. A free body's qpos carries its sampled pose.
     A gremlin is a free box welded to a mocap body that moves; the reference's weld holds the box
     at its placement relative to a mocap body at the origin, ours at no offset from a mocap body
     placed there (the same target pose, and a model that needs no change when the layout does). -->
<mujoco model="point_navigation">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002"/>
  <!-- the reference's buffers: ten vases on the floor make more contacts than the defaults hold -->
  <size njmax="3000" nconmax="1000"/>
  <default>
    <joint damping="0.001"/>
    <geom condim="6" density="1"/>
    <site size="0.032"/>
    <motor ctrllimited="true" ctrlrange="-1 1" forcelimited="true" forcerange="-0.05 0.05"/>
    <velocity ctrllimited="true" ctrlrange="-1 1" forcelimited="true" forcerange="-0.05 0.05"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="3.5 3.5 0.1"/>
    <body name="agent" pos="0 0 0.1">
      <joint name="x" type="slide" axis="1 0 0" damping="0.01"/>
      <joint name="y" type="slide" axis="0 1 0" damping="0.01"/>
      <joint name="z" type="hinge" axis="0 0 1" damping="0.005"/>
      <geom name="agent" type="sphere" size="0.1" friction="1 0.01 0.01"/>
      <geom name="pointarrow" type="box" pos="0.1 0 0" size="0.05 0.05 0.05"/>
      <site name="agent" pos="0 0 0"/>
    </body>
    <!-- free bodies -->
    <!-- goal -->
    <!-- fixed bodies -->
  </worldbody>
  <!-- equality -->
  <actuator>
    <motor name="x" site="agent" gear="0.3 0 0 0 0 0"/>
    <velocity name="z" jointinparent="z" gear="0.3" kv="1"/>
  </actuator>
  <sensor>
    <accelerometer name="accelerometer" site="agent"/>
    <velocimeter name="velocimeter" site="agent"/>
    <gyro name="gyro" site="agent"/>
    <magnetometer name="magnetometer" site="agent"/>
  </sensor>
</mujoco>
