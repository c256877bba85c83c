<?xml version="1.0"?>
<package format="3">
  <name>quadruped_common</name>
  <version>0.1.0</version>
  <description>
    What the quadruped packages share and no single one owns: crash-safe file writing with
    checksums (checkpoints, learning curves) and CSV output (ROS-free), and the nodes' parameter
    tables, help, parameter reader and main() (the reader and main are ROS glue).
  </description>
  <maintainer email="quadruped-mirror@example.com">Quadruped symmetry team</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <test_depend>rosunit</test_depend>
</package>
