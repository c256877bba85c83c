<?xml version="1.0"?>
<!-- Each offset is finite, but the knees' origins in the base frame add up to +-inf: the mirror of
     one minus the other is NaN, which every tolerance comparison lets through. -->
<robot name="overflowing_origin">
  <link name="torso"/>
  <link name="thigh_a"/>
  <link name="thigh_b"/>
  <link name="shin_a"/>
  <link name="shin_b"/>
  <joint name="hip_left" type="revolute">
    <parent link="torso"/><child link="thigh_a"/>
    <origin xyz="0 1.7e308 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <joint name="hip_right" type="revolute">
    <parent link="torso"/><child link="thigh_b"/>
    <origin xyz="0 -1.7e308 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <joint name="knee_left" type="revolute">
    <parent link="thigh_a"/><child link="shin_a"/>
    <origin xyz="0 1.7e308 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <joint name="knee_right" type="revolute">
    <parent link="thigh_b"/><child link="shin_b"/>
    <origin xyz="0 -1.7e308 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>
