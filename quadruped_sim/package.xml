<?xml version="1.0"?>
<package format="3">
  <name>quadruped_sim</name>
  <version>0.1.0</version>
  <description>
    The control-suite quadruped (MJCF for MuJoCo, URDF for rviz and the mirror) and its Move task
    (walk 0.5 m/s, run 5 m/s) as a ROS-free C++ library on MuJoCo 2.2: reset, step, observation layout,
    reward and divergence handling, with tests and a speed benchmark. sim_node puts it on the ROS graph
    (bundled steps, joint states, IMU, feet, tf, ground-truth odometry, /clock; lockstep or paced; actions by hand on command; pace, publish rate and episode length live by dynamic_reconfigure), lockstep_driver answers its steps.
  </description>
  <maintainer email="quadruped-mirror@example.com">Quadruped symmetry team</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <!-- Environment library -->
  <depend>mujoco</depend>
  <depend>quadruped_common</depend>

  <!-- ROS nodes: sim_node, lockstep_driver, bench_lockstep_ros. Build and exec only: no installed
       header includes them, so they are not exported (CATKIN_DEPENDS) to users of the libraries. -->
  <build_depend>roscpp</build_depend>
  <build_depend>dynamic_reconfigure</build_depend>
  <build_depend>quadruped_msgs</build_depend>
  <build_depend>geometry_msgs</build_depend>
  <build_depend>nav_msgs</build_depend>
  <build_depend>rosgraph_msgs</build_depend>
  <build_depend>sensor_msgs</build_depend>
  <build_depend>std_msgs</build_depend>
  <build_depend>std_srvs</build_depend>
  <build_depend>tf2_eigen</build_depend>
  <build_depend>tf2_msgs</build_depend>
  <exec_depend>roscpp</exec_depend>
  <exec_depend>dynamic_reconfigure</exec_depend>
  <exec_depend>quadruped_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>tf2_eigen</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>

  <!-- Tests: URDF forward kinematics against MuJoCo -->
  <depend>eigen</depend>
  <depend>urdfdom</depend>
  <test_depend>rosunit</test_depend>
</package>
