cmake_minimum_required(VERSION 3.0.2)
project(quadruped_symmetry)

find_package(catkin REQUIRED)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES quadruped_mirror
  DEPENDS EIGEN3
)

# ROS-free library: signed permutations and the sagittal mirror.
add_library(quadruped_mirror
  src/signed_permutation.cpp
)
target_include_directories(quadruped_mirror PUBLIC include ${EIGEN3_INCLUDE_DIRS})
target_compile_features(quadruped_mirror PUBLIC cxx_std_17)

install(TARGETS quadruped_mirror
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_signed_permutation test/test_signed_permutation.cpp)
  target_link_libraries(test_signed_permutation quadruped_mirror ${GTEST_MAIN_LIBRARIES})
endif()
