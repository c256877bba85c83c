<?xml version="1.0"?>
<package format="3">
  <name>quadruped_sim</name>
  <version>0.1.0</version>
  <description>
    The control-suite quadruped (MJCF for MuJoCo, URDF for rviz and the mirror) and its Move task
    (walk 0.5 m/s, run 5 m/s) as a ROS-free C++ library on MuJoCo 2.2: reset, step, observation layout,
    reward and divergence handling, with tests and a speed benchmark.
  </description>
  <maintainer email="quadruped-mirror@example.com">Quadruped symmetry team</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <!-- Environment library -->
  <depend>mujoco</depend>

  <!-- ROS nodes: sim_node, lockstep_driver, bench_lockstep_ros -->
  <depend>roscpp</depend>
  <depend>quadruped_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2_ros</depend>

  <!-- Tests: URDF forward kinematics against MuJoCo -->
  <test_depend>eigen</test_depend>
  <test_depend>urdfdom</test_depend>
  <test_depend>rosunit</test_depend>
</package>
