<?xml version="1.0"?>
<!-- A world link with a floating joint to the torso: mirror it with base_link "torso". -->
<robot name="floating_base">
  <link name="world"/><link name="torso"/><link name="a"/><link name="b"/>
  <joint name="world_to_torso" type="floating">
    <parent link="world"/><child link="torso"/><origin xyz="0 0.5 0.6" rpy="0.3 0.2 0.1"/>
  </joint>
  <joint name="hip_left" type="continuous">
    <parent link="torso"/><child link="a"/><origin xyz="0 0.2 0"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="hip_right" type="continuous">
    <parent link="torso"/><child link="b"/><origin xyz="0 -0.2 0"/><axis xyz="0 0 1"/>
  </joint>
</robot>
