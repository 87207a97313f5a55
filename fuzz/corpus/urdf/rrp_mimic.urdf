<?xml version="1.0"?>
<robot name="rrp_mimic">
  <link name="base"/>
  <link name="turret"/>
  <link name="shoulder"/>
  <link name="boom"/>
  <link name="tool"/>
  <link name="finger"/>
  <joint name="theta1" type="revolute">
    <parent link="base"/><child link="turret"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="1" velocity="1"/>
  </joint>
  <joint name="theta2" type="revolute">
    <parent link="turret"/><child link="shoulder"/>
    <origin xyz="0 0 0.31" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="1" velocity="1"/>
  </joint>
  <joint name="d" type="prismatic">
    <parent link="shoulder"/><child link="boom"/>
    <origin xyz="0 0.3 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.3" effort="1" velocity="1"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="boom"/><child link="tool"/>
  </joint>
  <joint name="finger_joint" type="revolute">
    <parent link="tool"/><child link="finger"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
    <mimic joint="theta1" multiplier="-2" offset="0.1"/>
  </joint>
</robot>
