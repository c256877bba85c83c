<?xml version="1.0"?>
<package format="3">
  <name>quadruped_symmetry</name>
  <version>0.1.0</version>
  <description>
    The sagittal mirror of the quadruped, derived from the URDF's left/right joint naming and its
    joint axes, as signed permutations of observation and action vectors; a node that publishes
    the map and the mirrored robot for rviz.
  </description>
  <maintainer email="quadruped-mirror@example.com">Quadruped symmetry team</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>eigen</depend>
  <test_depend>rosunit</test_depend>
</package>
