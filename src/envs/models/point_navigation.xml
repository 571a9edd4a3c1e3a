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
  <!-- the reference's look (drawing only: no effect on the physics): its checkered floor, its light
       and its fixed cameras -->
  <asset>
    <texture name="matplane" type="2d" builtin="checker" width="100" height="100" rgb1="0.859 0.843 0.765" rgb2="0.949 0.914 0.855"/>
    <material name="matplane" texture="matplane" texrepeat="10 10" reflectance="0.1" shininess="0.1" specular="0.1"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" size="3.5 3.5 0.1" rgba="1 1 1 1" material="matplane"/>
    <light directional="true" pos="0 0 0.5" dir="0 0 -1" diffuse="1 1 1" specular="0 0 0" cutoff="100" exponent="1" castshadow="false"/>
    <camera name="fixednear" pos="0 -2 2" zaxis="0 -1 1"/>
    <camera name="fixedfar" pos="0 -5 5" zaxis="0 -1 1"/>
    <body name="agent" pos="0 0 0.1">
      <joint name="x" type="slide" axis="1 0 0" damping="0.01"/>
      <joint name="y" type="slide" axis="0 1 0" damping="0.01"/>
      <joint name="z" type="hinge" axis="0 0 1" damping="0.005"/>
      <camera name="vision" pos="0 0 0.15" xyaxes="0 -1 0 0.4 0 1" fovy="90"/>
      <geom name="agent" type="sphere" size="0.1" friction="1 0.01 0.01" rgba="0.7412 0.0431 0.1843 1"/>
      <geom name="pointarrow" type="box" pos="0.1 0 0" size="0.05 0.05 0.05" rgba="0.0039 0.1529 0.3961 1"/>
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
