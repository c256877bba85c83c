<?xml version="1.0"?>
<!-- Origins and axes mirror, but knee_left hangs from hip_left while knee_right hangs from the torso. -->
<robot name="asymmetric_tree">
  <link name="torso"/><link name="thigh_left"/><link name="shin_left"/><link name="thigh_right"/><link name="shin_right"/>
  <joint name="hip_left" type="continuous">
    <parent link="torso"/><child link="thigh_left"/><origin xyz="0 0.2 0"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="knee_left" type="continuous">
    <parent link="thigh_left"/><child link="shin_left"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="hip_right" type="continuous">
    <parent link="torso"/><child link="thigh_right"/><origin xyz="0 -0.2 0"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="knee_right" type="continuous">
    <parent link="torso"/><child link="shin_right"/><origin xyz="0.3 -0.2 0"/><axis xyz="0 1 0"/>
  </joint>
</robot>
