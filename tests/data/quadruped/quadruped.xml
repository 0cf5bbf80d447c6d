<!-- A minimal quadruped for tests: proves the run loop is not beetle-specific. -->
<mujoco model="quadruped">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast"/>
  <default>
    <joint damping="0.05" armature="0.001"/>
    <position kp="8" dampratio="1" forcerange="-3 3" inheritrange="1"/>
    <geom contype="0" conaffinity="0"/>
  </default>
  <worldbody>
    <body name="torso" pos="0 0 0.1">
      <freejoint name="root"/>
      <geom type="box" size="0.13 0.06 0.02" mass="0.8" contype="8" conaffinity="1"/>
      <site name="imu"/>
      <body name="LF_hip" pos="0.1 0.06 0">
        <joint name="LF_swing" axis="0 0 1" range="-40 40"/>
        <geom type="capsule" fromto="0 0 0 0 0.03 0" size="0.008" mass="0.02"/>
        <body name="LF_knee_body" pos="0 0.03 0">
          <joint name="LF_lift" axis="1 0 0" range="-60 60"/>
          <geom type="capsule" fromto="0 0 0 0 0.02 -0.08" size="0.007" mass="0.03"/>
          <geom name="LF_foot" type="sphere" pos="0 0.02 -0.08" size="0.01" mass="0.005" contype="2" conaffinity="1" friction="1.2 0.005 0.0001"/>
        </body>
      </body>
      <body name="RF_hip" pos="0.1 -0.06 0">
        <joint name="RF_swing" axis="0 0 -1" range="-40 40"/>
        <geom type="capsule" fromto="0 0 0 0 -0.03 0" size="0.008" mass="0.02"/>
        <body name="RF_knee_body" pos="0 -0.03 0">
          <joint name="RF_lift" axis="-1 0 0" range="-60 60"/>
          <geom type="capsule" fromto="0 0 0 0 -0.02 -0.08" size="0.007" mass="0.03"/>
          <geom name="RF_foot" type="sphere" pos="0 -0.02 -0.08" size="0.01" mass="0.005" contype="2" conaffinity="1" friction="1.2 0.005 0.0001"/>
        </body>
      </body>
      <body name="LH_hip" pos="-0.1 0.06 0">
        <joint name="LH_swing" axis="0 0 1" range="-40 40"/>
        <geom type="capsule" fromto="0 0 0 0 0.03 0" size="0.008" mass="0.02"/>
        <body name="LH_knee_body" pos="0 0.03 0">
          <joint name="LH_lift" axis="1 0 0" range="-60 60"/>
          <geom type="capsule" fromto="0 0 0 0 0.02 -0.08" size="0.007" mass="0.03"/>
          <geom name="LH_foot" type="sphere" pos="0 0.02 -0.08" size="0.01" mass="0.005" contype="2" conaffinity="1" friction="1.2 0.005 0.0001"/>
        </body>
      </body>
      <body name="RH_hip" pos="-0.1 -0.06 0">
        <joint name="RH_swing" axis="0 0 -1" range="-40 40"/>
        <geom type="capsule" fromto="0 0 0 0 -0.03 0" size="0.008" mass="0.02"/>
        <body name="RH_knee_body" pos="0 -0.03 0">
          <joint name="RH_lift" axis="-1 0 0" range="-60 60"/>
          <geom type="capsule" fromto="0 0 0 0 -0.02 -0.08" size="0.007" mass="0.03"/>
          <geom name="RH_foot" type="sphere" pos="0 -0.02 -0.08" size="0.01" mass="0.005" contype="2" conaffinity="1" friction="1.2 0.005 0.0001"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="LF_swing" joint="LF_swing"/>
    <position name="LF_lift" joint="LF_lift"/>
    <position name="RF_swing" joint="RF_swing"/>
    <position name="RF_lift" joint="RF_lift"/>
    <position name="LH_swing" joint="LH_swing"/>
    <position name="LH_lift" joint="LH_lift"/>
    <position name="RH_swing" joint="RH_swing"/>
    <position name="RH_lift" joint="RH_lift"/>
  </actuator>
  <sensor>
    <framexaxis name="torso_xaxis" objtype="site" objname="imu"/>
    <contact name="LF_ground" geom1="LF_foot" body2="world" data="found"/>
    <contact name="RF_ground" geom1="RF_foot" body2="world" data="found"/>
    <contact name="LH_ground" geom1="LH_foot" body2="world" data="found"/>
    <contact name="RH_ground" geom1="RH_foot" body2="world" data="found"/>
  </sensor>
</mujoco>
