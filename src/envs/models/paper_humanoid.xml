<!-- saferl: the "simple humanoid" of the CPO paper's experiments (rllab's): no abdomen joints,
     two-joint hips, knees and two-joint shoulders, 10 motors. rllab's torque ranges are
     [-100, 100] (legs) and [-20, 20] (shoulders) with gear 1; here controls are in [-1, 1] with
     those gears. Body inertias are given explicitly, as in the original. -->
<mujoco model="paper_humanoid">
  <compiler coordinate="local" angle="radian"/>
  <option timestep="0.01" integrator="RK4"/>
  <default>
    <joint limited="true" armature="1" damping="1"/>
    <geom condim="3" conaffinity="0" margin="0.1" friction="1 0.5 0.5"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" pos="0 0 0" size="40 40 40" conaffinity="1" condim="3"/>
    <body name="torso" pos="0 0 1.4">
      <inertial pos="0 0 0.0403624" mass="8.32208" diaginertia="0.159056 0.147471 0.0330627"/>
      <joint name="root" type="free" limited="false" pos="0 0 0" axis="0 0 1" margin="0.01" armature="0" damping="0"/>
      <geom name="torso1" type="capsule" size="0.07 0.07" pos="0 0 0" quat="0.707107 0.707107 0 0"/>
      <geom name="head" type="sphere" size="0.09" pos="0 0 0.19"/>
      <geom name="uwaist" type="capsule" size="0.06 0.06" pos="0 0 -0.12" quat="0.707107 0.707107 0 0"/>
      <body name="pelvis" pos="0 0 -0.425" quat="0.999998 0 -0.002 0">
        <inertial pos="-0.0148387 0 0.0387097" quat="0.997805 0 0.0662273 0" mass="7.88854" diaginertia="0.0795697 0.0619562 0.0449816"/>
        <geom name="lwaist" type="capsule" size="0.06 0.06" pos="0 0 0.15" quat="0.707107 0.707107 0 0"/>
        <geom name="butt" type="capsule" size="0.09 0.07" pos="-0.02 0 0" quat="0.707107 0.707107 0 0"/>
        <body name="right_thigh" pos="0 -0.1 -0.04">
          <inertial pos="0 0.005 -0.17" quat="0.999892 0.0147011 0 0" mass="5.37761" diaginertia="0.0792387 0.0792387 0.0113602"/>
          <joint name="right_hip1" type="hinge" pos="0 0 0" axis="1 0 0" stiffness="10" range="-0.15 0.0872665" margin="0.01"/>
          <joint name="right_hip3" type="hinge" pos="0 0 0" axis="0 1 0" stiffness="20" range="-1.91986 0.174533" margin="0.01"/>
          <geom name="right_thigh1" type="capsule" size="0.065 0.170074" pos="0 0.005 -0.17" quat="0.999892 0.0147011 0 0"/>
          <body name="right_shin" pos="0 0.01 -0.403">
            <inertial pos="0 0 -0.181" mass="3.10016" diaginertia="0.045501 0.045501 0.00372174"/>
            <joint name="right_knee" type="hinge" pos="0 0 0.05" axis="0 -1 0" range="-1.3 -0.0349066" margin="0.01"/>
            <geom name="right_shin1" type="capsule" size="0.049 0.181" pos="0 0 -0.181"/>
            <body name="right_foot" pos="0 0 -0.45">
              <geom name="right_foot" type="sphere" size="0.075" pos="0 0 0.1"/>
            </body>
          </body>
        </body>
        <body name="left_thigh" pos="0 0.1 -0.04">
          <inertial pos="0 -0.005 -0.17" quat="0.999892 -0.0147011 0 0" mass="5.37761" diaginertia="0.0792387 0.0792387 0.0113602"/>
          <joint name="left_hip1" type="hinge" pos="0 0 0" axis="-1 0 0" stiffness="10" range="-0.15 0.0872665" margin="0.01"/>
          <joint name="left_hip3" type="hinge" pos="0 0 0" axis="0 1 0" stiffness="20" range="-1.91986 0.174533" margin="0.01"/>
          <geom name="left_thigh1" type="capsule" size="0.065 0.170074" pos="0 -0.005 -0.17" quat="0.999892 -0.0147011 0 0"/>
          <body name="left_shin" pos="0 -0.01 -0.403">
            <inertial pos="0 0 -0.181" mass="3.10016" diaginertia="0.045501 0.045501 0.00372174"/>
            <joint name="left_knee" type="hinge" pos="0 0 0.05" axis="0 -1 0" range="-1.3 -0.0349066" margin="0.01"/>
            <geom name="left_shin1" type="capsule" size="0.049 0.181" pos="0 0 -0.181"/>
            <body name="left_foot" pos="0 0 -0.45">
              <geom name="left_foot" type="sphere" size="0.075" pos="0 0 0.1"/>
            </body>
          </body>
        </body>
      </body>
      <body name="right_upper_arm" pos="0 -0.17 0.06">
        <inertial pos="0.08 -0.08 -0.08" quat="0.888074 -0.325058 -0.325058 0" mass="1.59406" diaginertia="0.0139972 0.0139972 0.00127525"/>
        <joint name="right_shoulder1" type="hinge" pos="0 0 0" axis="0 -0.707107 0.707107" stiffness="1" range="-1.0472 0.785398" margin="0.01"/>
        <joint name="right_shoulder2" type="hinge" pos="0 0 0" axis="0.816497 0.408248 0.408248" stiffness="1" range="-0.785398 0.785398" margin="0.01"/>
        <geom name="right_uarm1" type="capsule" size="0.04 0.2" pos="0.08 -0.08 -0.08" quat="0.888074 -0.325058 -0.325058 0"/>
      </body>
      <body name="left_upper_arm" pos="0 0.17 0.06">
        <inertial pos="0.08 0.08 -0.08" quat="0.888074 0.325058 -0.325058 0" mass="1.59406" diaginertia="0.0139972 0.0139972 0.00127525"/>
        <joint name="left_shoulder1" type="hinge" pos="0 0 0" axis="0 0.707107 0.707107" stiffness="1" range="-1.0472 0.785398" margin="0.01"/>
        <joint name="left_shoulder2" type="hinge" pos="0 0 0" axis="0.816497 -0.408248 0.408248" stiffness="1" range="-0.785398 0.785398" margin="0.01"/>
        <geom name="left_uarm1" type="capsule" size="0.04 0.2" pos="0.08 0.08 -0.08" quat="0.888074 0.325058 -0.325058 0"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="right_hip1" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="right_hip3" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="right_knee" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="left_hip1" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="left_hip3" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="left_knee" gear="100" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="right_shoulder1" gear="20" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="right_shoulder2" gear="20" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="left_shoulder1" gear="20" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="left_shoulder2" gear="20" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
