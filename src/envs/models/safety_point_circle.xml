<!-- saferl: Safety-Gymnasium's point robot in its Circle world. The robot: a sphere with a small box
     marking its heading, sliding in x and y and turning about z; a force motor along its heading
     and a velocity servo on the turn, both with controls in [-1, 1] and forces within 0.05. The
     circle is drawn only (it does not collide). Our robot starts at the origin with qpos carrying
     its sampled position and heading; the reference places its body there instead, which is the
     same physics in another frame. -->
<mujoco model="safety_point_circle">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002"/>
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
    <body name="circle" pos="0 0 0.01">
      <geom name="circle" type="cylinder" size="1.5 0.01" contype="0" conaffinity="0" rgba="0 1 0 0.1"/>
    </body>
  </worldbody>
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
