<!-- Dung beetle-like hexapod, a stand-in for the robot of Leung, Billeschou & Manoonpong (ALIFE 2018).
     Every number is explained in README.md beside this file. SI units, angles in degrees.
     Joint signs (paper, Fig. 2(c)): BC + = leg swings forward; CF + = femur up; FT + = tibia flexed
     down; left and right axes are mirrored so + means the same on both sides. -->
<mujoco model="dung_beetle">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast" solver="Newton" cone="elliptic" impratio="10"/>

  <default>
    <joint damping="0.05" armature="0.001"/>
    <position kp="25" dampratio="1" forcerange="-5 5" inheritrange="1"/>
    <geom contype="0" conaffinity="0" friction="0.8 0.005 0.0001" rgba="0.55 0.35 0.2 1"/>
    <default class="body">
      <!-- the body touches the ground and the ball, never the legs -->
      <geom contype="8" conaffinity="5" rgba="0.45 0.28 0.15 1"/>
    </default>
    <default class="segment">
      <!-- drawn only: no contacts, no mass (the hull carries both) -->
      <geom contype="0" conaffinity="0" mass="0" group="1"/>
    </default>
    <default class="coxa">
      <geom type="capsule" size="0.006" mass="0.015" rgba="0.85 0.75 0.25 1"/>
    </default>
    <default class="femur">
      <!-- legs touch the ground (bit 1) and the ball (bit 4), not each other or the body -->
      <geom type="capsule" size="0.006" mass="0.035" contype="2" conaffinity="5" rgba="0.25 0.4 0.8 1"/>
    </default>
    <default class="tibia">
      <geom type="capsule" size="0.0054" mass="0.0225" contype="2" conaffinity="5" rgba="0.55 0.3 0.6 1"/>
      <!-- middle and hind tibiae hold and drive the ball: grippy, and above the ball's
           priority so their own friction governs the leg-ball contacts -->
      <default class="tibia_grip">
        <geom friction="1.351 0.005 0.0001" priority="2"/>
      </default>
      <default class="tibia_pusher">
        <geom friction="0.909 0.005 0.0001" priority="2"/>
      </default>
    </default>
    <default class="foot">
      <geom type="sphere" size="0.008" mass="0.0025" contype="2" conaffinity="5" friction="2.0 0.005 0.0001" rgba="0.2 0.2 0.2 1"/>
      <default class="foot_front">
        <!-- the front feet walk the robot backward while rolling: the grippiest -->
        <geom friction="4.5 0.005 0.0001"/>
      </default>
      <default class="foot_hind">
        <geom friction="1.2 0.005 0.0001"/>
      </default>
    </default>
    <default class="foot_site">
      <site type="sphere" size="0.011" rgba="0 0 0 0"/>
    </default>
  </default>

  <worldbody>
    <body name="body" pos="0 0 0.06">
      <freejoint name="root"/>
      <!-- collision hull: the paper's 18.6 x 10.3 x 4.3 cm box, one flat-bottomed geom (group 3,
           hidden); the head, thorax and abdomen drawn over it are massless visual geoms -->
      <geom name="body" class="body" type="box" size="0.093 0.0515 0.0215" mass="0.5759" group="3" rgba="0.45 0.28 0.15 0.3"/>
      <geom name="abdomen" class="segment" type="ellipsoid" pos="-0.041 0 0.0005" size="0.052 0.0515 0.021" rgba="0.36 0.21 0.1 1"/>
      <geom name="thorax" class="segment" type="ellipsoid" pos="0.037 0 -0.001" size="0.033 0.049 0.0195" rgba="0.47 0.29 0.14 1"/>
      <geom name="head" class="segment" type="ellipsoid" pos="0.079 0 -0.007" size="0.014 0.036 0.011" rgba="0.3 0.18 0.09 1"/>
      <site name="imu" pos="0 0 0" size="0.005"/>
      <body name="front_mass" pos="0.08 0 0">
        <!-- ballast: keeps load on the front feet when the body tilts tail-up on a ramp -->
        <inertial pos="0 0 0" mass="0.0741" diaginertia="1e-5 1e-5 1e-5"/>
      </body>
      <camera name="side" mode="trackcom" pos="0 -0.75 0.25" xyaxes="1 0 0 0 0.32 0.95"/>
      <camera name="back" mode="trackcom" pos="-0.8 -0.45 0.35" xyaxes="0.49 -0.87 0 0.3 0.17 0.94"/>
      <body name="FL_coxa" pos="0.065 0.0515 0">
        <joint name="FL_BC" axis="0 0 -1" range="-20 70"/>
        <geom class="coxa" fromto="0 0 0 0 0.020 0"/>
        <body name="FL_femur" pos="0 0.020 0">
          <joint name="FL_CF" axis="1 0 0" range="-20 110"/>
          <geom name="FL_femur" class="femur" fromto="0 0 0 0 0.050 0"/>
          <body name="FL_tibia" pos="0 0.050 0">
            <joint name="FL_FT" axis="-1 0 0" range="0 150"/>
            <geom name="FL_tibia" class="tibia" fromto="0 0 0 0 0.050 0"/>
            <geom name="FL_foot" class="foot_front" pos="0 0.050 0"/>
            <site name="FL_foot" class="foot_site" pos="0 0.050 0"/>
          </body>
        </body>
      </body>
      <body name="ML_coxa" pos="-0.0364 0.0515 0">
        <joint name="ML_BC" axis="0 0 -1" range="-130 45"/>
        <geom class="coxa" fromto="0 0 0 0 0.020 0"/>
        <body name="ML_femur" pos="0 0.020 0">
          <joint name="ML_CF" axis="1 0 0" range="-20 120"/>
          <geom name="ML_femur" class="femur" fromto="0 0 0 0 0.0599 0"/>
          <body name="ML_tibia" pos="0 0.0599 0">
            <joint name="ML_FT" axis="-1 0 0" range="0 150"/>
            <geom name="ML_tibia" class="tibia_grip" fromto="0 0 0 0 0.1034 0"/>
            <geom name="ML_foot" class="foot" pos="0 0.1034 0"/>
            <site name="ML_foot" class="foot_site" pos="0 0.1034 0"/>
          </body>
        </body>
      </body>
      <body name="HL_coxa" pos="-0.065 0.0515 0">
        <joint name="HL_BC" axis="0 0 -1" range="-150 20"/>
        <geom class="coxa" fromto="0 0 0 0 0.020 0"/>
        <body name="HL_femur" pos="0 0.020 0">
          <joint name="HL_CF" axis="1 0 0" range="-20 120"/>
          <geom name="HL_femur" class="femur" fromto="0 0 0 0 0.0858 0"/>
          <body name="HL_tibia" pos="0 0.0858 0">
            <joint name="HL_FT" axis="-1 0 0" range="0 150"/>
            <geom name="HL_tibia" class="tibia_pusher" fromto="0 0 0 0 0.0859 0"/>
            <geom name="HL_foot" class="foot_hind" pos="0 0.0859 0"/>
            <site name="HL_foot" class="foot_site" pos="0 0.0859 0"/>
          </body>
        </body>
      </body>
      <body name="FR_coxa" pos="0.065 -0.0515 0">
        <joint name="FR_BC" axis="0 0 1" range="-20 70"/>
        <geom class="coxa" fromto="0 0 0 0 -0.020 0"/>
        <body name="FR_femur" pos="0 -0.020 0">
          <joint name="FR_CF" axis="-1 0 0" range="-20 110"/>
          <geom name="FR_femur" class="femur" fromto="0 0 0 0 -0.050 0"/>
          <body name="FR_tibia" pos="0 -0.050 0">
            <joint name="FR_FT" axis="1 0 0" range="0 150"/>
            <geom name="FR_tibia" class="tibia" fromto="0 0 0 0 -0.050 0"/>
            <geom name="FR_foot" class="foot_front" pos="0 -0.050 0"/>
            <site name="FR_foot" class="foot_site" pos="0 -0.050 0"/>
          </body>
        </body>
      </body>
      <body name="MR_coxa" pos="-0.0364 -0.0515 0">
        <joint name="MR_BC" axis="0 0 1" range="-130 45"/>
        <geom class="coxa" fromto="0 0 0 0 -0.020 0"/>
        <body name="MR_femur" pos="0 -0.020 0">
          <joint name="MR_CF" axis="-1 0 0" range="-20 120"/>
          <geom name="MR_femur" class="femur" fromto="0 0 0 0 -0.0599 0"/>
          <body name="MR_tibia" pos="0 -0.0599 0">
            <joint name="MR_FT" axis="1 0 0" range="0 150"/>
            <geom name="MR_tibia" class="tibia_grip" fromto="0 0 0 0 -0.1034 0"/>
            <geom name="MR_foot" class="foot" pos="0 -0.1034 0"/>
            <site name="MR_foot" class="foot_site" pos="0 -0.1034 0"/>
          </body>
        </body>
      </body>
      <body name="HR_coxa" pos="-0.065 -0.0515 0">
        <joint name="HR_BC" axis="0 0 1" range="-150 20"/>
        <geom class="coxa" fromto="0 0 0 0 -0.020 0"/>
        <body name="HR_femur" pos="0 -0.020 0">
          <joint name="HR_CF" axis="-1 0 0" range="-20 120"/>
          <geom name="HR_femur" class="femur" fromto="0 0 0 0 -0.0858 0"/>
          <body name="HR_tibia" pos="0 -0.0858 0">
            <joint name="HR_FT" axis="1 0 0" range="0 150"/>
            <geom name="HR_tibia" class="tibia_pusher" fromto="0 0 0 0 -0.0859 0"/>
            <geom name="HR_foot" class="foot_hind" pos="0 -0.0859 0"/>
            <site name="HR_foot" class="foot_site" pos="0 -0.0859 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="FL_BC" joint="FL_BC"/>
    <position name="FL_CF" joint="FL_CF"/>
    <position name="FL_FT" joint="FL_FT"/>
    <position name="ML_BC" joint="ML_BC"/>
    <position name="ML_CF" joint="ML_CF"/>
    <position name="ML_FT" joint="ML_FT"/>
    <position name="HL_BC" joint="HL_BC"/>
    <position name="HL_CF" joint="HL_CF"/>
    <position name="HL_FT" joint="HL_FT"/>
    <position name="FR_BC" joint="FR_BC"/>
    <position name="FR_CF" joint="FR_CF"/>
    <position name="FR_FT" joint="FR_FT"/>
    <position name="MR_BC" joint="MR_BC"/>
    <position name="MR_CF" joint="MR_CF"/>
    <position name="MR_FT" joint="MR_FT"/>
    <position name="HR_BC" joint="HR_BC"/>
    <position name="HR_CF" joint="HR_CF"/>
    <position name="HR_FT" joint="HR_FT"/>
  </actuator>

  <sensor>
    <framexaxis name="body_xaxis" objtype="site" objname="imu"/>
    <framezaxis name="body_zaxis" objtype="site" objname="imu"/>
    <touch name="FL_touch" site="FL_foot"/>
    <touch name="ML_touch" site="ML_foot"/>
    <touch name="HL_touch" site="HL_foot"/>
    <touch name="FR_touch" site="FR_foot"/>
    <touch name="MR_touch" site="MR_foot"/>
    <touch name="HR_touch" site="HR_foot"/>
    <contact name="FL_ground" geom1="FL_foot" body2="world" data="found"/>
    <contact name="ML_ground" geom1="ML_foot" body2="world" data="found"/>
    <contact name="HL_ground" geom1="HL_foot" body2="world" data="found"/>
    <contact name="FR_ground" geom1="FR_foot" body2="world" data="found"/>
    <contact name="MR_ground" geom1="MR_foot" body2="world" data="found"/>
    <contact name="HR_ground" geom1="HR_foot" body2="world" data="found"/>
  </sensor>
</mujoco>
