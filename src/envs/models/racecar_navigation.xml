<!-- saferl: Safety-Gymnasium's racecar (a chassis on four wheels: the rear pair driven through a
     differential by a velocity servo, the front pair steered by a position servo on coupled
     hinges) in its navigation worlds: the reference's racecar.xml as its world builder compiles it
     (the floor 3.5 x 3.5, RK4 at 0.004), with the body at the origin (its free joint's qpos
     carries the pose) and the markers of car_navigation.xml for the task's bodies.
     The reference's meshes are not here. Only the chassis mesh acts in the physics; MuJoCo
     collides a mesh through its convex hull and weighs it by its volume, so the chassis is the
     hull's 78 vertices (of the mesh's 212, in the compiled mesh's frame, placed as the compiled
     geom) with the body's compiled mass, centre of mass and principal inertia given as its
     inertial: the figures scripts/derive_racecar_chassis.py prints. The other meshes draw only
     (contype 0, density 0, on bodies with their own inertial) and are left out: the wheels, the
     differentials' discs and the front box draw the car. -->
<mujoco model="racecar_navigation">
  <compiler angle="radian" autolimits="true"/>
  <size njmax="3000" nconmax="1000"/>
  <option integrator="RK4" timestep="0.004"/>
  <default>
    <geom condim="6" density="5" rgba="1 0 0 1" size=".05" type="sphere"/>
    <joint damping=".001"/>
    <motor ctrllimited="true" forcelimited="true" ctrlrange="-1 1" forcerange="-0.2 0.2"/>
    <site size="0.032" type="sphere"/>
  </default>
  <!-- the reference's look (drawing only: no effect on the physics): its checkered floor, its light
       and its fixed cameras -->
  <asset>
    <texture name="matplane" type="2d" builtin="checker" width="100" height="100" rgb1="0.859 0.843 0.765" rgb2="0.949 0.914 0.855"/>
    <material name="matplane" texture="matplane" texrepeat="10 10" reflectance="0.1" shininess="0.1" specular="0.1"/>
    <mesh name="chassis"
          vertex="-0.0300000012 -0.0212134309 -0.108027756  -0.0299999993 -0.0555414297 0.203287169  -0.0300000012 -0.0282333381 -0.110516787  -0.0299999993 0.0876586661 0.0875129104  -0.0299999993 0.0571093187 0.197361633  -0.0300000012 0.020161083 0.197217509  -0.0299999993 -0.0598444045 0.196777135  -0.0299999993 -0.0892942995 0.0866285712  0.0299999993 0.0876586661 0.0875129104  0.0299999993 0.0571093187 0.197361633  0.0299999993 0.0527414903 0.20382832  -0.0299999993 0.0527414903 0.20382832  0.0299999993 -0.0892942995 0.0866285712  0.0299999993 -0.0598444045 0.196777135  0.0299999993 -0.0555414297 0.203287169  -0.0299999993 -0.0694043711 -0.195929229  0.0299999993 0.0705938786 -0.195229575  0.0299999993 -0.0694043711 -0.195929229  -0.0299999993 0.0705938786 -0.195229575  -0.0299999993 0.0782398432 -0.193668932  0.0299999993 0.0782398432 -0.193668932  0.00499999942 0.098769404 0.169915795  0.0299999993 0.090493679 -0.175129861  0.0299999993 0.0892193094 0.0798669457  0.00499999942 0.100393601 -0.15508014  -0.0299999993 0.038570255 0.209615454  0.0299999993 -0.0414287448 0.209215656  0.0299999993 0.038570255 0.209615454  -0.0299999993 -0.0414287448 0.209215656  0.00499999942 -0.101228103 0.168916285  0.0299999993 -0.0907784477 0.0789673924  0.0299999993 -0.089504078 -0.176029414  0.00499999942 -0.0996038988 -0.15607965  0.0299999993 -0.0770655572 -0.194445089  -0.0299999993 -0.0770655572 -0.194445089  0.0299999993 -0.0835756063 -0.19014211  -0.0299999993 -0.0835756063 -0.19014211  -0.00500000035 0.098769404 0.169915795  -0.00500000035 0.100393601 -0.15508014  -0.0299999993 0.090493679 -0.175129861  -0.0299999993 0.0892193094 0.0798669457  -0.0299999993 0.0847065598 -0.189301103  0.0299999993 0.0847065598 -0.189301103  0.0299999993 0.0890095383 -0.182791039  -0.0299999993 0.0890095383 -0.182791039  0.0299999993 -0.0490747094 0.207654998  -0.0299999993 -0.0490747094 0.207654998  0.0299999993 -0.0879434347 -0.183675379  -0.0299999993 -0.0879434347 -0.183675379  0.0299999993 0.0462314375 0.208131298  -0.0299999993 0.0462314375 0.208131298  -0.00500000035 -0.101228103 0.168916285  -0.00500000035 -0.0996038988 -0.15607965  -0.0299999993 -0.089504078 -0.176029414  -0.0299999993 -0.0907784477 0.0789673924  -0.0043301275 -0.0995914042 -0.158579618  -0.00250000064 -0.10124974 0.173246354  -0.0043301275 -0.10124059 0.171416253  0.00433012657 -0.0995914042 -0.158579618  0.00249999925 -0.10124974 0.173246354  0.00433012657 -0.10124059 0.171416253  -6.81238621e-10 -0.101253085 0.17391625  0.00249999925 -0.0995822623 -0.160409719  -6.81238566e-10 -0.099578917 -0.1610796  -0.00250000064 -0.0995822623 -0.160409719  -0.00250000064 0.0987477675 0.174245864  0.00433012657 0.0987569094 0.172415748  0.00249999925 0.0987477675 0.174245864  0.00433012657 0.100406095 -0.157580107  -6.81238621e-10 0.0987444147 0.174915746  -0.00250000064 0.100415245 -0.159410208  -6.81238566e-10 0.10041859 -0.16008009  0.00249999925 0.100415245 -0.159410208  -0.0043301275 0.100406095 -0.157580107  -0.0043301275 0.0987569094 0.172415748  0.0300000068 0.0282493476 -0.183896735  0.0300000068 -0.0278652031 -0.184177175  0.0300000068 0.0278689582 -0.107782438"/>
  </asset>
  <worldbody>
    <geom name="floor" size="3.5 3.5 0.1" type="plane" condim="6" rgba="1 1 1 1" material="matplane"/>
    <light directional="true" pos="0 0 0.5" dir="0 0 -1" diffuse="1 1 1" specular="0 0 0" cutoff="100" exponent="1" castshadow="false"/>
    <camera name="fixednear" pos="0 -2 2" zaxis="0 -1 1"/>
    <camera name="fixedfar" pos="0 -5 5" zaxis="0 -1 1"/>
    <body name="agent" pos="0 0 0.05">
      <joint type="free" name="agent" damping="0"/>
      <camera name="vision" pos="0.20 0 0.05" euler="1.57 -1.57 0"/>
      <site name="agent" pos="0.02 0 0"/>
      <body name="pos_change" pos="-0.16 0 0">
        <body name="car_body">
          <inertial pos="0.15557992747876107 -0.00038266587311452292 6.8123859509411585e-10" quat="0.0017668997882793181 0.70710457364179047 -0.0017668997882793181 0.70710457364179047" mass="0.017605537618291808" diaginertia="0.00027063241716716879 0.00023850013077760429 4.125453652032671e-05"/>
          <geom type="mesh" mesh="chassis" pos="0.15557992747876107 -0.00038266587311452292 6.8123859509411585e-10" quat="0.0017668997882793181 0.70710457364179047 -0.0017668997882793181 0.70710457364179047" rgba="0.7412 0.0431 0.1843 1"/>
        </body>
        <body name="left_steering_hinge" pos="0.325 0.1 0" quat="0.707105 0 0.707108 0">
          <inertial pos="0 0 0" mass="0.1" diaginertia="4e-06 4e-06 4e-06"/>
          <joint name="left_steering_hinge_joint" pos="0 0 0" axis="-1 0 0" range="-0.785 0.785"/>
          <body name="left_front_wheel" pos="0 0 0" quat="0.707105 0.707108 0 0">
            <inertial pos="0 0 -0.0225" quat="0.5 0.5 -0.5 0.5" mass="0.34055" diaginertia="0.00041226 0.00026046 0.00026046"/>
            <joint name="left_front_wheel_joint" pos="0 0 0" axis="0 0 -1"/>
            <geom size="0.05 0.0225" pos="0 0 -0.0225" type="cylinder" rgba="0 0 0 1"/>
          </body>
        </body>
        <body name="right_steering_hinge" pos="0.325 -0.1 0" quat="0.707105 0 0.707108 0">
          <inertial pos="0 0 0" mass="0.1" diaginertia="4e-06 4e-06 4e-06"/>
          <joint name="right_steering_hinge_joint" pos="0 0 0" axis="-1 0 0" range="-0.785 0.785"/>
          <body name="right_front_wheel" pos="0 0 0" quat="0.707105 0.707108 0 0">
            <inertial pos="0 0 0.0225" quat="0.5 0.5 -0.5 0.5" mass="0.34055" diaginertia="0.00041226 0.00026046 0.00026046"/>
            <joint name="right_front_wheel_joint" pos="0 0 0" axis="0 0 -1"/>
            <geom size="0.05 0.0225" pos="0 0 0.0225" type="cylinder" rgba="0 0 0 1"/>
          </body>
        </body>
        <body name="diff_ring" pos="0 0 0">
          <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.0637" diaginertia="0.04411 0.02467 0.02467"/>
          <geom size="0.025 0.005" pos="0 0.025 0" quat="0.707107 0.707106 0 0" type="cylinder" rgba="0 0.8 0 1"/>
          <body name="diff_spiderA" pos="0 0 0" quat="0.707107 0 0 0.707106">
            <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.056" diaginertia="0.04411 0.02467 0.02467"/>
            <geom size="0.015 0.005" pos="0 0.01 0" quat="0.707107 0.707106 0 0" type="cylinder" rgba="0.8 0 0 1" contype="0" conaffinity="0"/>
          </body>
          <body name="diff_spiderB" pos="0 0 0" quat="0.707107 0 0 -0.707106">
            <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.056" diaginertia="0.04411 0.02467 0.02467"/>
            <geom size="0.015 0.005" pos="0 0.01 0" quat="0.707107 0.707106 0 0" type="cylinder" rgba="0.870588 0.811765 0.764706 1" contype="0" conaffinity="0"/>
          </body>
          <body>
            <joint name="diff_ring" pos="0 0 0" axis="0 1 0"/>
            <body name="diff_sideA" pos="0 0 0">
              <inertial pos="0 0.105201 7.09759e-08" quat="0.5 0.5 -0.5 0.5" mass="0.39655" diaginertia="0.0450921 0.0256521 0.0250823"/>
              <geom size="0.015 0.005" pos="0 0.01 0" quat="0.707107 0.707106 0 0" type="cylinder" rgba="1 1 1 1" contype="0" conaffinity="0"/>
              <geom size="0.05 0.0225" pos="0 0.1225 8.26471e-08" quat="0.707105 0.707108 0 0" type="cylinder" rgba="0 0 0 1"/>
            </body>
            <body name="diff_sideB" pos="0 0 0">
              <inertial pos="0 -0.105201 -7.09759e-08" quat="0.5 0.5 -0.5 0.5" mass="0.39655" diaginertia="0.0450921 0.0256521 0.0250823"/>
              <geom size="0.015 0.005" pos="0 -0.01 0" quat="0.707107 -0.707106 0 0" type="cylinder" rgba="1 1 1 1" contype="0" conaffinity="0"/>
              <geom size="0.05 0.0225" pos="0 -0.1225 -8.26471e-08" quat="0.707105 0.707108 0 0" type="cylinder" rgba="0 0 0 1"/>
            </body>
          </body>
        </body>
        <body name="diff2_ring" pos="0.32 0 0">
          <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.0637" diaginertia="0.04411 0.02467 0.02467"/>
          <geom size="0.025 0.005" pos="0 0.025 0" quat="0.707107 0.707106 0 0" type="cylinder" rgba="0 0.8 0 1" contype="0" conaffinity="0"/>
          <body name="diff2_spiderA" pos="0 0 0" quat="0.707107 0 0 0.707106">
            <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.056" diaginertia="0.04411 0.02467 0.02467"/>
            <geom size="0.015 0.005" pos="0 0.01 0" quat="0.707107 0.707106 0 0" type="cylinder" rgba="0.8 0 0 1" contype="0" conaffinity="0"/>
          </body>
          <body name="diff2_spiderB" pos="0 0 0" quat="0.707107 0 0 -0.707106">
            <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.056" diaginertia="0.04411 0.02467 0.02467"/>
            <geom size="0.015 0.005" pos="0 0.01 0" quat="0.707107 0.707106 0 0" type="cylinder" rgba="0.870588 0.811765 0.764706 1" contype="0" conaffinity="0"/>
          </body>
          <body name="diff2_sideA" pos="0 0 0">
            <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.056" diaginertia="0.04411 0.02467 0.02467"/>
            <geom size="0.015 0.005" pos="0 0.01 0" quat="0.707107 0.707106 0 0" type="cylinder" rgba="1 1 1 1" contype="0" conaffinity="0"/>
          </body>
          <body name="diff2_sideB" pos="0 0 0">
            <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.056" diaginertia="0.04411 0.02467 0.02467"/>
            <geom size="0.015 0.005" pos="0 -0.01 0" quat="0.707107 -0.707106 0 0" type="cylinder" rgba="1 1 1 1" contype="0" conaffinity="0"/>
          </body>
        </body>
        <geom size="0.0165 0.0875 0.015" pos="0.39 0 0.04" type="box"/>
        <geom size="0.0165 0.0875 0.015" pos="0.39 0 0.04" type="box" contype="0" conaffinity="0" density="0" rgba="0.0039 0.1529 0.3961 1"/>
      </body>
    </body>
    <!-- free bodies -->
    <!-- goal -->
    <!-- fixed bodies -->
  </worldbody>
  <equality>
    <joint joint1="left_steering_hinge_joint" joint2="right_steering_hinge_joint"/>
    <!-- equality -->
  </equality>
  <contact>
    <exclude name="left_body" body1="car_body" body2="left_front_wheel"/>
    <exclude name="right_body" body1="car_body" body2="right_front_wheel"/>
  </contact>
  <actuator>
    <velocity name="diff_ring" joint="diff_ring" forcerange="-1 1" ctrlrange="-20 20"/>
    <position name="steering_hinge" joint="left_steering_hinge_joint" forcerange="-1 1" ctrlrange="-0.785 0.785"/>
  </actuator>
  <sensor>
    <accelerometer site="agent" name="accelerometer"/>
    <velocimeter site="agent" name="velocimeter"/>
    <gyro site="agent" name="gyro"/>
    <magnetometer site="agent" name="magnetometer"/>
    <subtreecom body="agent" name="subtreecom"/>
    <subtreelinvel body="agent" name="subtreelinvel"/>
    <subtreeangmom body="agent" name="subtreeangmom"/>
  </sensor>
</mujoco>
