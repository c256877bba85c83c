cmake_minimum_required(VERSION 3.10)
project(quadruped_symmetry)

find_package(catkin REQUIRED COMPONENTS quadruped_common geometry_msgs quadruped_msgs quadruped_sim roscpp sensor_msgs tf2 tf2_eigen tf2_ros)
find_package(Eigen3 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(urdfdom_headers REQUIRED)
find_package(console_bridge REQUIRED)
find_package(tinyxml2 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES quadruped_mirror quadruped_move_mirror
  CATKIN_DEPENDS quadruped_sim
  DEPENDS EIGEN3
)

# ROS-free library: signed permutations, side-token pairing, the URDF joint mirror and the
# observation/action mirrors. urdfdom stays out of its headers.
add_library(quadruped_mirror
  src/joint_mirror.cpp
  src/link_balls.cpp
  src/pose_mirror.cpp
  src/sagittal_mirror.cpp
  src/side_names.cpp
  src/signed_permutation.cpp
  src/urdf_joints.cpp
  src/vector_mirror.cpp
)
target_include_directories(quadruped_mirror PUBLIC include)
target_link_libraries(quadruped_mirror
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model tinyxml2::tinyxml2 console_bridge::console_bridge)
target_compile_features(quadruped_mirror PUBLIC cxx_std_17)

# The Move environment's mirror in one call, and the mirror of its physics state (ROS-free too).
add_library(quadruped_move_mirror src/move_mirror.cpp)
target_link_libraries(quadruped_move_mirror PUBLIC quadruped_mirror quadruped_move_env)

# Prints the mirror of the project's robot as JSON.
add_executable(print_mirror src/print_mirror.cpp)
target_link_libraries(print_mirror quadruped_move_mirror)

# ROS glue: publishes the map, the mirrored joint states and the mirrored torso frame.
add_executable(symmetry_node nodes/symmetry_node.cpp)
target_include_directories(symmetry_node PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(symmetry_node quadruped_move_mirror quadruped_param_reader ${catkin_LIBRARIES})
add_dependencies(symmetry_node ${catkin_EXPORTED_TARGETS})

install(TARGETS quadruped_mirror quadruped_move_mirror
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS print_mirror symmetry_node
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_signed_permutation test/test_signed_permutation.cpp)
  target_link_libraries(test_signed_permutation quadruped_mirror ${GTEST_MAIN_LIBRARIES})

  # Side tokens, URDF geometry checks and the vector mirrors, on the fixtures in test/fixtures.
  catkin_add_gtest(test_mirror_derivation
    test/test_joint_mirror.cpp
    test/test_pose_mirror.cpp
    test/test_side_names.cpp
    test/test_vector_mirror.cpp)
  target_link_libraries(test_mirror_derivation quadruped_mirror ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_mirror_derivation PRIVATE
    QUADRUPED_SYMMETRY_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/test/fixtures")

  # The project's robot: the derived maps against the reference's rule, and against MuJoCo.
  catkin_add_gtest(test_move_mirror test/test_move_mirror.cpp test/test_mirrored_physics.cpp)
  target_link_libraries(test_move_mirror quadruped_move_mirror ${GTEST_MAIN_LIBRARIES})

  # The node's parameter table and its --help (the ROS-free header beside the node).
  catkin_add_gtest(test_symmetry_node_params test/test_symmetry_node_params.cpp)
  target_include_directories(test_symmetry_node_params PRIVATE nodes ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_symmetry_node_params ${GTEST_MAIN_LIBRARIES})
endif()

# libFuzzer targets (-DQUADRUPED_FUZZ=ON, launch_scripts/scripts/fuzz.sh) and the gtest replaying their corpus.
include(fuzz/fuzz.cmake)
