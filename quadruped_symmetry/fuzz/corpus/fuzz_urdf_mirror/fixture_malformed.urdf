<?xml version="1.0"?>
<robot name="broken">
  <link name="torso">
  <joint name="yaw_left" type="revolute">
</robot>
