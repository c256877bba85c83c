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
  <!-- Mirror libraries (ROS-free) -->
  <depend>eigen</depend>
  <build_depend>urdfdom</build_depend>
  <build_depend>urdfdom_headers</build_depend>
  <build_depend>console_bridge</build_depend>
  <build_depend>tinyxml2</build_depend>
  <exec_depend>urdfdom</exec_depend>
  <exec_depend>console_bridge</exec_depend>
  <exec_depend>tinyxml2</exec_depend>
  <depend>quadruped_sim</depend>
  <depend>quadruped_common</depend>
  <!-- symmetry_node -->
  <build_depend>roscpp</build_depend>
  <build_depend>sensor_msgs</build_depend>
  <build_depend>geometry_msgs</build_depend>
  <build_depend>tf2</build_depend>
  <build_depend>tf2_ros</build_depend>
  <build_depend>tf2_eigen</build_depend>
  <build_depend>quadruped_msgs</build_depend>
  <exec_depend>roscpp</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>tf2</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>tf2_eigen</exec_depend>
  <exec_depend>quadruped_msgs</exec_depend>
  <test_depend>rosunit</test_depend>
</package>
