cmake_minimum_required(VERSION 3.10)
project(quadruped_sim)

# ---------------------------------------------------------------------------------------------
# Dependencies
# ---------------------------------------------------------------------------------------------
# The components are the ROS nodes' (section "ROS nodes" at the end); the library uses none.
# quadruped_common: the episode seeds the learner uses too (seeds.h).
find_package(catkin REQUIRED COMPONENTS
  quadruped_common dynamic_reconfigure geometry_msgs nav_msgs quadruped_msgs roscpp rosgraph_msgs sensor_msgs std_msgs
  std_srvs tf2_eigen tf2_msgs)
# MuJoCo 2.2 (Debian's libmujoco-dev) provides the imported target mujoco::mujoco; catkin_package
# exports plain variables, so they are filled from the target.
# (GLVND: the OpenGL that MuJoCo's config looks for, chosen here to keep CMake quiet about it.)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(mujoco REQUIRED)
# The URDF (the sim's joint frames for a paused viewer, the model consistency test): urdfdom and Eigen.
find_package(urdfdom REQUIRED)
find_package(Eigen3 REQUIRED)
get_target_property(mujoco_INCLUDE_DIRS mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(mujoco_LIBRARIES mujoco::mujoco)

# The sim node's live settings (pace, publish_rate, episode_steps): quadruped_sim/SimConfig.h.
generate_dynamic_reconfigure_options(cfg/Sim.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES quadruped_move_env quadruped_sim_node_logic
  CATKIN_DEPENDS quadruped_common
  DEPENDS mujoco
)

# ---------------------------------------------------------------------------------------------
# ROS-free environment library: the Move task on MuJoCo. Sources are listed explicitly (nodes of
# this package must not land in it).
# ---------------------------------------------------------------------------------------------
set(quadruped_move_env_sources
    src/task.cpp
    src/action_mapping.cpp
    src/model_paths.cpp
    src/move_reward.cpp
    src/random_orientation.cpp
    src/divergence.cpp
    src/observation_index.cpp
    src/move_env.cpp
    )

add_library(quadruped_move_env ${quadruped_move_env_sources})
target_include_directories(quadruped_move_env PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(quadruped_move_env PUBLIC mujoco::mujoco)
target_compile_features(quadruped_move_env PUBLIC cxx_std_17)
# Where defaultModelPath()/defaultUrdfPath() look (after $QUADRUPED_SIM_SHARE_DIR).
target_compile_definitions(quadruped_move_env PRIVATE
  QUADRUPED_SIM_INSTALL_SHARE_DIR="${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}"
  QUADRUPED_SIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

install(TARGETS quadruped_move_env
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY models urdf
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---------------------------------------------------------------------------------------------
# Benchmark: env steps per second against raw MuJoCo (a program, not a test)
# ---------------------------------------------------------------------------------------------
add_executable(bench_move_env bench/bench_move_env.cpp)
target_link_libraries(bench_move_env quadruped_move_env)
install(TARGETS bench_move_env RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---------------------------------------------------------------------------------------------
# Tests (gtest)
# ---------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  foreach(test_name
      test_move_reward
      test_move_env
      )
    catkin_add_gtest(${test_name} test/${test_name}.cpp)
    target_link_libraries(${test_name} quadruped_move_env ${GTEST_MAIN_LIBRARIES})
  endforeach()

  # URDF and MJCF describe one robot: urdfdom parses, Eigen does the forward kinematics.
  catkin_add_gtest(test_model_consistency test/test_model_consistency.cpp)
  target_include_directories(test_model_consistency PRIVATE ${urdfdom_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
  target_link_libraries(test_model_consistency quadruped_move_env ${urdfdom_LIBRARIES} ${GTEST_MAIN_LIBRARIES})
endif()

# ---------------------------------------------------------------------------------------------
# ROS nodes
# ---------------------------------------------------------------------------------------------
# The sim node's logic without ROS (action gate, seed sequences, monotonic sim clock, the URDF's
# joint frames): unit-tested here, and linked by the rostest nodes of quadruped_launch.
add_library(quadruped_sim_node_logic
  src/action_gate.cpp
  src/joint_frames.cpp
  src/seed_sequence.cpp
  src/sim_clock.cpp
)
target_include_directories(quadruped_sim_node_logic PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(quadruped_sim_node_logic SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
target_compile_features(quadruped_sim_node_logic PUBLIC cxx_std_17)
target_link_libraries(quadruped_sim_node_logic PUBLIC quadruped_common ${urdfdom_LIBRARIES})

# sim_node puts the environment on the ROS graph; lockstep_driver answers its steps (recording, demos).
add_executable(sim_node
  nodes/env_step_message.cpp
  nodes/robot_topics.cpp
  nodes/sim_node.cpp
)
add_executable(lockstep_driver nodes/lockstep_driver.cpp)
# Lockstep over ROS against the library in-process (a program, run by bench/bench_lockstep_ros.sh).
add_executable(bench_lockstep_ros bench/bench_lockstep_ros.cpp)
foreach(node sim_node lockstep_driver bench_lockstep_ros)
  target_include_directories(${node} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
  target_link_libraries(${node} quadruped_move_env quadruped_sim_node_logic quadruped_param_reader ${catkin_LIBRARIES})
  add_dependencies(${node} ${catkin_EXPORTED_TARGETS})
endforeach()
add_dependencies(sim_node ${PROJECT_NAME}_gencfg)

install(TARGETS bench_lockstep_ros lockstep_driver quadruped_sim_node_logic sim_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# bench/bench_lockstep_ros.sh works on a source checkout (it sources a devel space); not installed.

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_sim_node_logic test/test_sim_node_logic.cpp)
  target_link_libraries(test_sim_node_logic quadruped_sim_node_logic ${GTEST_MAIN_LIBRARIES})
  # The nodes' parameter tables and their --help (the ROS-free headers beside the nodes).
  catkin_add_gtest(test_node_params test/test_node_params.cpp)
  target_include_directories(test_node_params PRIVATE nodes)
  target_link_libraries(test_node_params quadruped_sim_node_logic quadruped_move_env ${GTEST_MAIN_LIBRARIES})
  catkin_add_gtest(test_joint_frames test/test_joint_frames.cpp)
  target_include_directories(test_joint_frames SYSTEM PRIVATE ${EIGEN3_INCLUDE_DIRS})
  target_link_libraries(test_joint_frames quadruped_sim_node_logic quadruped_move_env ${GTEST_MAIN_LIBRARIES})
endif()

# libFuzzer targets (-DQUADRUPED_FUZZ=ON, launch_scripts/scripts/fuzz.sh) and the gtest replaying their corpus.
include(fuzz/fuzz.cmake)
