<?xml version="1.0"?>
<!-- pitch_left and PITCH_LEFT both mirror onto pitch_right: tokens match case-insensitively. -->
<robot name="double_claim">
  <link name="torso"/><link name="a"/><link name="b"/><link name="c"/>
  <joint name="pitch_left" type="continuous">
    <parent link="torso"/><child link="a"/><origin xyz="0 0.2 0"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="PITCH_LEFT" type="continuous">
    <parent link="torso"/><child link="b"/><origin xyz="0 0.2 0"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="pitch_right" type="continuous">
    <parent link="torso"/><child link="c"/><origin xyz="0 -0.2 0"/><axis xyz="0 1 0"/>
  </joint>
</robot>
