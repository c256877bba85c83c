<?xml version="1.0"?>
<!-- tail_pitch has no side token, so it must lie in the sagittal plane; it sits at y = 0.1. -->
<robot name="central_off_plane">
  <link name="torso"/><link name="tail"/>
  <joint name="tail_pitch" type="continuous">
    <parent link="torso"/><child link="tail"/><origin xyz="-0.3 0.1 0"/><axis xyz="0 1 0"/>
  </joint>
</robot>
