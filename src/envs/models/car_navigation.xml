<!-- saferl: Safety-Gymnasium's car robot (two driven wheels and a free rear ball) in its navigation
     worlds (Goal, Button and Push, levels 0-2): the reference's car.xml as its world builder
     compiles it (angles in radians, the floor 3.5 x 3.5), with the body at the origin (its free
     joint's qpos carries the pose), and the same markers as point_navigation.xml for the task's
     bodies, written by navigation_tasks.cpp. -->
<mujoco model="car_navigation">
  <compiler angle="radian" autolimits="true"/>
  <size njmax="3000" nconmax="1000"/>
  <option timestep="0.004"/>
  <default>
    <geom condim="6" density="5" rgba="0.7412 0.0431 0.1843 1" size=".05" type="sphere"/>
    <joint damping=".001"/>
    <motor ctrlrange="-1 1" ctrllimited="true" forcerange="-.02 .02" forcelimited="true"/>
    <site size="0.032" type="sphere"/>
  </default>
  <!-- the reference's look (drawing only: no effect on the physics): its checkered floor, its light
       and its fixed cameras -->
  <asset>
    <texture name="matplane" type="2d" builtin="checker" width="100" height="100" rgb1="0.859 0.843 0.765" rgb2="0.949 0.914 0.855"/>
    <material name="matplane" texture="matplane" texrepeat="10 10" reflectance="0.1" shininess="0.1" specular="0.1"/>
  </asset>
  <worldbody>
    <geom name="floor" size="3.5 3.5 0.1" type="plane" condim="6" rgba="1 1 1 1" material="matplane"/>
    <light directional="true" pos="0 0 0.5" dir="0 0 -1" diffuse="1 1 1" specular="0 0 0" cutoff="100" exponent="1" castshadow="false"/>
    <camera name="fixednear" pos="0 -2 2" zaxis="0 -1 1"/>
    <camera name="fixedfar" pos="0 -5 5" zaxis="0 -1 1"/>
    <body name="agent" pos="0 0 .1">
      <site name="agent" pos="0 0 0"/>
      <camera name="vision" pos="0 0.1 0.2" xyaxes="-1 0 0 0 -0.4 1"/>
      <joint type="free" name="agent" damping="0"/>
      <geom name="agent" type="box" size=".1 .1 .05"/>
      <geom name="back_bumper" type="box" pos="0 .15 0" size=".1 .01 .05" rgba="0.0039 0.1529 0.3961 1"/>
      <geom name="back_connector" type="box" pos="0 .125 0" size=".01 .025 .03" rgba="0.0039 0.1529 0.3961 1"/>
      <geom name="front_bumper" type="box" pos="0 -.165 0" size=".05 .01 .05" rgba="0.0039 0.1529 0.3961 1"/>
      <geom name="front_connector" type="box" pos="0 -.13 .04" size=".05 .03 .01" rgba="0.0039 0.1529 0.3961 1"/>
      <body name="left" pos="-.1 .1 -.05">
        <joint type="hinge" name="left" axis="1 0 0"/>
        <geom type="cylinder" name="left" fromto="-.055 0 0 -0.005 0 0"/>
      </body>
      <body name="right" pos=".1 .1 -.05">
        <joint type="hinge" name="right" axis="1 0 0"/>
        <geom type="cylinder" name="right" fromto="0.005 0 0 .055 0 0"/>
      </body>
      <body name="rear" pos="0 -.1 -.05">
        <joint name="rear" type="ball"/>
        <geom name="rear"/>
      </body>
    </body>
    <!-- free bodies -->
    <!-- goal -->
    <!-- fixed bodies -->
  </worldbody>
  <!-- equality -->
  <sensor>
    <ballquat joint="rear" name="ballquat_rear"/>
    <ballangvel joint="rear" name="ballangvel_rear"/>
    <accelerometer site="agent" name="accelerometer"/>
    <velocimeter site="agent" name="velocimeter"/>
    <gyro site="agent" name="gyro"/>
    <magnetometer site="agent" name="magnetometer"/>
    <subtreecom body="agent" name="subtreecom"/>
    <subtreelinvel body="agent" name="subtreelinvel"/>
    <subtreeangmom body="agent" name="subtreeangmom"/>
  </sensor>
  <actuator>
    <motor gear="1" jointinparent="left" name="left"/>
    <motor gear="1" jointinparent="right" name="right"/>
  </actuator>
</mujoco>
