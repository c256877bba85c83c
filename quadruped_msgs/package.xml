<?xml version="1.0"?>
<package format="3">
  <name>quadruped_msgs</name>
  <version>0.1.0</version>
  <description>Messages and services of the quadruped symmetry suite: bundled environment steps, actions,
    the observation layout, the mirror map, learner statistics, reset and step services.</description>
  <maintainer email="quadruped-mirror@example.com">Quadruped symmetry team</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
