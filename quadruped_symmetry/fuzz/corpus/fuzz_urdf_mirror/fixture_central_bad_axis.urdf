<?xml version="1.0"?>
<!-- tail_twist has no side token; its axis (0.6, 0.8, 0) reflects to (-0.6, 0.8, 0): neither itself nor its opposite. -->
<robot name="central_bad_axis">
  <link name="torso"/><link name="tail"/>
  <joint name="tail_twist" type="continuous">
    <parent link="torso"/><child link="tail"/><origin xyz="-0.3 0 0"/><axis xyz="0.6 0.8 0"/>
  </joint>
</robot>
