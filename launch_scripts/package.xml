<?xml version="1.0"?>
<package format="3">
  <name>quadruped_launch</name>
  <version>0.1.0</version>
  <description>
    Bring-up of the quadruped symmetry suite: launch files, rviz configs, rostest files and the
    scripts behind the README's commands (set-up, training, tests).
  </description>
  <maintainer email="quadruped-mirror@example.com">Quadruped symmetry team</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <test_depend>rostest</test_depend>
</package>
