<?xml version="1.0"?>
<robot name="odd">
  <link name="base"/>
  <link name="arm"/>
  <joint name="shoulder" type="telescopic">
    <parent link="base"/>
    <child link="arm"/>
  </joint>
</robot>
