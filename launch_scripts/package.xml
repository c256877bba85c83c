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

  <!-- sim.launch, record.launch -->
  <exec_depend>quadruped_sim</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <!-- symmetry.launch -->
  <exec_depend>quadruped_symmetry</exec_depend>
  <!-- train.launch, learner.launch -->
  <exec_depend>quadruped_mpo</exec_depend>
  <!-- the command line on the suite's topics and services (README: the sim by hand) -->
  <exec_depend>rostopic</exec_depend>
  <exec_depend>rosservice</exec_depend>
  <!-- rostests of the sim node -->
  <test_depend>rosbag</test_depend>
  <test_depend>roscpp</test_depend>
  <test_depend>quadruped_msgs</test_depend>
  <test_depend>quadruped_sim</test_depend>
  <test_depend>geometry_msgs</test_depend>
  <test_depend>nav_msgs</test_depend>
  <test_depend>rosgraph_msgs</test_depend>
  <test_depend>rosservice</test_depend>
  <test_depend>rostopic</test_depend>
  <test_depend>sensor_msgs</test_depend>
  <test_depend>std_srvs</test_depend>
  <test_depend>tf2_msgs</test_depend>
  <test_depend>xmlrpcpp</test_depend>
  <!-- dynparam: the sim's live settings (sim_reconfigure.test) -->
  <test_depend>dynamic_reconfigure</test_depend>
  <!-- rostests of the learner node (and its in-process twin) -->
  <test_depend>quadruped_mpo</test_depend>
  <!-- rostests of the symmetry node -->
  <test_depend>quadruped_symmetry</test_depend>
  <test_depend>tf2_eigen</test_depend>
  <test_depend>tf2_ros</test_depend>
</package>
