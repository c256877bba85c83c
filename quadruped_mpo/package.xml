<?xml version="1.0"?>
<package format="3">
  <name>quadruped_mpo</name>
  <version>0.1.0</version>
  <description>
    The MPO learner (Abdolmaleki et al. 2018, decoupled KL of 1812.02256) with the paper's mirrored-data
    augmentation, as a ROS-free C++17/Eigen float32 library: networks with hand-written backward passes,
    the losses as free functions, the learner with checkpoints, and the replay buffer it learns from.
  </description>
  <maintainer email="quadruped-mirror@example.com">Quadruped symmetry team</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>quadruped_common</depend>
  <depend>quadruped_symmetry</depend>
  <!-- the in-process runner (quadruped_mpo_experiment, train_move) drives the Move environment -->
  <depend>quadruped_sim</depend>
  <!-- the learner node (nodes/learner_node.cpp) only; the libraries are ROS-free -->
  <build_depend>roscpp</build_depend>
  <exec_depend>roscpp</exec_depend>
  <depend>rosbag</depend>
  <!-- the learner's bag records further topics of any type (~record_topics: ShapeShifter) -->
  <build_depend>topic_tools</build_depend>
  <exec_depend>topic_tools</exec_depend>
  <build_depend>std_msgs</build_depend>
  <exec_depend>std_msgs</exec_depend>
  <build_depend>quadruped_msgs</build_depend>
  <exec_depend>quadruped_msgs</exec_depend>
  <test_depend>rosunit</test_depend>
</package>
