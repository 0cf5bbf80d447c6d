<mujoco model="quadruped scene">
  <include file="quadruped.xml"/>
  <worldbody>
    <light pos="0 0 2" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="5 5 0.05" contype="1" conaffinity="14"/>
  </worldbody>
</mujoco>
