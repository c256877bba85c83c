<?xml version="1.0"?>
<!-- hip_left is a hinge, hip_right a slider. -->
<robot name="type_mismatch">
  <link name="torso"/><link name="a"/><link name="b"/>
  <joint name="hip_left" type="continuous">
    <parent link="torso"/><child link="a"/><origin xyz="0 0.2 0"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="hip_right" type="prismatic">
    <parent link="torso"/><child link="b"/><origin xyz="0 -0.2 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
