<!-- Flat ground, light and sky for the dung beetle robot. Slopes and the ball are added by
     netspec.scenes (MjSpec), so one file serves every slope angle. -->
<mujoco model="dung_beetle scene">
  <include file="dung_beetle.xml"/>
  <statistic center="0 0 0.05" extent="0.5"/>
  <visual>
    <global offwidth="1280" offheight="720"/>
    <quality offsamples="0" shadowsize="1024"/>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
  </visual>
  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.75 0.82 0.9" rgb2="0.95 0.95 0.97" width="256" height="256"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.76 0.62" rgb2="0.74 0.68 0.55" width="300" height="300"/>
    <material name="ground" texture="grid" texrepeat="20 20" reflectance="0"/>
  </asset>
  <worldbody>
    <light pos="0 0 2" dir="0 0 -1" directional="true"/>
    <!-- the ground: touches legs (bit 2), ball (bit 4) and body (bit 8) -->
    <geom name="floor" type="plane" size="10 10 0.05" material="ground" contype="1" conaffinity="14" friction="1.0 0.005 0.0001"/>
  </worldbody>
</mujoco>
