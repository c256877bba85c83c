<?xml version="1.0"?>
<!-- Well-formed XML, but the joint's child link does not exist: urdfdom refuses it. -->
<robot name="invalid">
  <link name="torso"/>
  <joint name="yaw_left" type="revolute">
    <parent link="torso"/><child link="nowhere"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
