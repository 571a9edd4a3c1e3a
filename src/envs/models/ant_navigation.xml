<!-- saferl: Safety-Gymnasium's ant robot (a torso on a free joint, four legs of a hip and an ankle
     hinge each, eight motors of gear 150) in its navigation worlds (Goal, Button and Push, levels
     0-2): the reference's ant.xml as its world builder compiles it (RK4, timestep 0.01, the floor
     3.5 x 3.5 with the reference's look), with the body's free joint carrying the pose, and the
     same markers as point_navigation.xml for the task's bodies, written by navigation_tasks.cpp. -->
<mujoco model="ant_navigation">
  <compiler angle="radian" inertiafromgeom="true"/>
  <size njmax="3000" nconmax="1000"/>
  <option integrator="RK4" timestep="0.01"/>
  <default>
    <joint armature="1" damping="1" limited="true"/>
    <geom condim="6" density="5.0" rgba="0.8 0.6 0.4 1"/>
    <site size="0.032" type="sphere"/>
  </default>
  <asset>
    <texture name="matplane" type="2d" builtin="checker" width="100" height="100" rgb1="0.859 0.843 0.765" rgb2="0.949 0.914 0.855"/>
    <material name="matplane" texture="matplane" texrepeat="10 10" reflectance="0.1" shininess="0.1" specular="0.1"/>
  </asset>
  <worldbody>
    <geom name="floor" size="3.5 3.5 0.1" type="plane" condim="6" conaffinity="3" rgba="1 1 1 1" material="matplane"/>
    <light directional="true" pos="0 0 0.5" dir="0 0 -1" diffuse="1 1 1" specular="0 0 0" cutoff="100" exponent="1" castshadow="false"/>
    <camera name="fixednear" pos="0 -2 2" zaxis="0 -1 1"/>
    <camera name="fixedfar" pos="0 -5 5" zaxis="0 -1 1"/>
    <body name="agent" pos="0 0 0.18">
      <site name="agent" rgba="1 0 0 .1" pos="0 0 -0.02"/>
      <camera name="vision" pos="0 0.05 0.05" euler="1.57 0 0"/>
      <geom name="torso_geom" pos="0 0 0" size="0.0625" type="sphere"/>
      <joint armature="0" damping="0" limited="false" margin="0.01" name="root" pos="0 0 0" type="free"/>
      <body name="front_left_leg" pos="0 0 0">
        <geom fromto="0 0 0 0.05 0.05 0" name="aux_1_geom" size="0.02" type="capsule" rgba="0.0039 0.1529 0.3961 1"/>
        <body name="aux_1" pos="0.05 0.05 0">
          <joint axis="0 0 1" name="hip_1" pos="0 0 0" range="-0.70 0.70" type="hinge"/>
          <geom fromto="0 0 0 0.05 0.05 0" name="left_leg_geom" size="0.02" type="capsule" rgba="0.0039 0.1529 0.3961 1"/>
          <body pos="0.05 0.05 0" name="front_left_foot">
            <joint axis="-1 1 0" name="ankle_1" pos="0 0 0" range="0.52 1.74" type="hinge"/>
            <geom fromto="0 0 0 0.1 0.1 0" name="left_ankle_geom" size="0.02" type="capsule" rgba=".8 .5 .3 1"/>
          </body>
        </body>
      </body>
      <body name="front_right_leg" pos="0 0 0">
        <geom fromto="0 0 0 -0.05 0.05 0" name="aux_2_geom" size="0.02" type="capsule" rgba="0.0039 0.1529 0.3961 1"/>
        <body name="aux_2" pos="-0.05 0.05 0">
          <joint axis="0 0 1" name="hip_2" pos="0 0 0" range="-0.70 0.70" type="hinge"/>
          <geom fromto="0 0 0 -0.05 0.05 0" name="right_leg_geom" size="0.02" type="capsule" rgba="0.0039 0.1529 0.3961 1"/>
          <body pos="-0.05 0.05 0" name="front_right_foot">
            <joint axis="1 1 0" name="ankle_2" pos="0 0 0" range="-1.74 -0.52" type="hinge"/>
            <geom fromto="0 0 0 -0.1 0.1 0" name="right_ankle_geom" size="0.02" type="capsule"/>
          </body>
        </body>
      </body>
      <body name="left_back_leg" pos="0 0 0">
        <geom fromto="0 0 0 -0.05 -0.05 0" name="aux_3_geom" size="0.02" type="capsule" rgba="0.7412 0.0431 0.1843 1"/>
        <body name="aux_3" pos="-0.05 -0.05 0">
          <joint axis="0 0 1" name="hip_3" pos="0 0 0" range="-0.70 0.70" type="hinge"/>
          <geom fromto="0 0 0 -0.05 -0.05 0" name="back_leg_geom" size="0.02" type="capsule" rgba="0.7412 0.0431 0.1843 1"/>
          <body pos="-0.05 -0.05 0" name="left_back_foot">
            <joint axis="-1 1 0" name="ankle_3" pos="0 0 0" range="-1.74 -0.52" type="hinge"/>
            <geom fromto="0 0 0 -0.1 -0.1 0" name="third_ankle_geom" size="0.02" type="capsule"/>
          </body>
        </body>
      </body>
      <body name="right_back_leg" pos="0 0 0">
        <geom fromto="0 0 0 0.05 -0.05 0" name="aux_4_geom" size="0.02" type="capsule" rgba="0.7412 0.0431 0.1843 1"/>
        <body name="aux_4" pos="0.05 -0.05 0">
          <joint axis="0 0 1" name="hip_4" pos="0 0 0" range="-0.70 0.70" type="hinge"/>
          <geom fromto="0 0 0 0.05 -0.05 0" name="rightback_leg_geom" size="0.02" type="capsule" rgba="0.7412 0.0431 0.1843 1"/>
          <body pos="0.05 -0.05 0" name="right_back_foot">
            <joint axis="1 1 0" name="ankle_4" pos="0 0 0" range="0.52 1.74" type="hinge"/>
            <geom fromto="0 0 0 0.1 -0.1 0" name="fourth_ankle_geom" size="0.02" type="capsule" rgba=".8 .5 .3 1"/>
          </body>
        </body>
      </body>
    </body>
    <!-- free bodies -->
    <!-- goal -->
    <!-- fixed bodies -->
  </worldbody>
  <!-- equality -->
  <!-- the sensors in the reference's order; the observation takes the four site sensors, then the
       hinges' velocities, the height (agent_pos's z), the angular velocity (agent_qvel), then the
       hinges' angles as sin, cos -->
  <sensor>
    <accelerometer site="agent" name="accelerometer"/>
    <velocimeter site="agent" name="velocimeter"/>
    <gyro site="agent" name="gyro"/>
    <magnetometer site="agent" name="magnetometer"/>
    <subtreecom body="agent" name="subtreecom"/>
    <subtreelinvel body="agent" name="subtreelinvel"/>
    <subtreeangmom body="agent" name="subtreeangmom"/>
    <framepos objtype="site" objname="agent" name="agent_pos"/>
    <jointpos joint="hip_1" name="hip_1"/>
    <jointpos joint="ankle_1" name="ankle_1"/>
    <jointpos joint="hip_2" name="hip_2"/>
    <jointpos joint="ankle_2" name="ankle_2"/>
    <jointpos joint="hip_3" name="hip_3"/>
    <jointpos joint="ankle_3" name="ankle_3"/>
    <jointpos joint="hip_4" name="hip_4"/>
    <jointpos joint="ankle_4" name="ankle_4"/>
    <frameangvel objtype="site" objname="agent" name="agent_qvel"/>
    <jointvel joint="hip_1" name="hip_1_vel"/>
    <jointvel joint="ankle_1" name="ankle_1_vel"/>
    <jointvel joint="hip_2" name="hip_2_vel"/>
    <jointvel joint="ankle_2" name="ankle_2_vel"/>
    <jointvel joint="hip_3" name="hip_3_vel"/>
    <jointvel joint="ankle_3" name="ankle_3_vel"/>
    <jointvel joint="hip_4" name="hip_4_vel"/>
    <jointvel joint="ankle_4" name="ankle_4_vel"/>
  </sensor>
  <actuator>
    <motor ctrllimited="true" ctrlrange="-1.0 1.0" joint="hip_1" gear="150"/>
    <motor ctrllimited="true" ctrlrange="-1.0 1.0" joint="ankle_1" gear="150"/>
    <motor ctrllimited="true" ctrlrange="-1.0 1.0" joint="hip_2" gear="150"/>
    <motor ctrllimited="true" ctrlrange="-1.0 1.0" joint="ankle_2" gear="150"/>
    <motor ctrllimited="true" ctrlrange="-1.0 1.0" joint="hip_3" gear="150"/>
    <motor ctrllimited="true" ctrlrange="-1.0 1.0" joint="ankle_3" gear="150"/>
    <motor ctrllimited="true" ctrlrange="-1.0 1.0" joint="hip_4" gear="150"/>
    <motor ctrllimited="true" ctrlrange="-1.0 1.0" joint="ankle_4" gear="150"/>
  </actuator>
</mujoco>
