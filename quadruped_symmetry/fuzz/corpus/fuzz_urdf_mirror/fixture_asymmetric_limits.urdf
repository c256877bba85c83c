<?xml version="1.0"?>
<!-- Pitch axes keep their sign (+1), so the limits must be equal; they are swapped and negated. -->
<robot name="asymmetric_limits">
  <link name="torso"/>
  <link name="leg_a"/>
  <link name="leg_b"/>
  <joint name="pitch_left" type="revolute">
    <parent link="torso"/><child link="leg_a"/>
    <origin xyz="0.2 0.2 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="1" effort="10" velocity="1"/>
  </joint>
  <joint name="pitch_right" type="revolute">
    <parent link="torso"/><child link="leg_b"/>
    <origin xyz="0.2 -0.2 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="0.5" effort="10" velocity="1"/>
  </joint>
</robot>
