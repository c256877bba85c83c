cmake_minimum_required(VERSION 3.10)
project(quadruped_mpo)

find_package(catkin REQUIRED COMPONENTS quadruped_common quadruped_symmetry)
find_package(Eigen3 REQUIRED)
# Eigen spreads its matrix products over threads through OpenMP (Eigen::setNbThreads).
find_package(OpenMP)

# Portable by default; -DQUADRUPED_MPO_MARCH=native lets the compiler use this CPU's vector units
# (AVX2/AVX-512) in the learner's matrix products, at the cost of running only on such CPUs.
set(QUADRUPED_MPO_MARCH "" CACHE STRING "value for -march= on the learner library (empty: compiler default)")

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES quadruped_mpo_core
  CATKIN_DEPENDS quadruped_common quadruped_symmetry
  DEPENDS EIGEN3
)

# ROS-free library: networks, losses, learner, checkpoints, replay buffer. Sources are listed
# explicitly (ROS nodes of this package must not land in it); the guard keeps this file valid
# while the sources are being written.
set(quadruped_mpo_core_sources)
foreach(source
    src/mpo_config.cpp
    src/layers.cpp
    src/mlp.cpp
    src/gaussian_policy.cpp
    src/critic.cpp
    src/adam.cpp
    src/mpo_losses.cpp
    src/mirror_augmentation.cpp
    src/mpo_learner.cpp
    src/checkpoint.cpp
    src/replay_buffer.cpp
    src/n_step_adder.cpp
    )
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
    list(APPEND quadruped_mpo_core_sources ${source})
  endif()
endforeach()

include_directories(include ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

add_library(quadruped_mpo_core ${quadruped_mpo_core_sources})
target_link_libraries(quadruped_mpo_core PUBLIC ${catkin_LIBRARIES})
target_compile_features(quadruped_mpo_core PUBLIC cxx_std_17)
if(OpenMP_CXX_FOUND)
  target_link_libraries(quadruped_mpo_core PUBLIC OpenMP::OpenMP_CXX)
endif()
if(QUADRUPED_MPO_MARCH)
  target_compile_options(quadruped_mpo_core PRIVATE -march=${QUADRUPED_MPO_MARCH})
endif()

# Gradient steps per second of the learner at the reference sizes (a program, not a test).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_mpo_step.cpp)
  add_executable(bench_mpo_step bench/bench_mpo_step.cpp)
  target_link_libraries(bench_mpo_step quadruped_mpo_core)
  if(QUADRUPED_MPO_MARCH)
    target_compile_options(bench_mpo_step PRIVATE -march=${QUADRUPED_MPO_MARCH})
  endif()
  install(TARGETS bench_mpo_step RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

# Replay throughput at the reference sizes: adds, sampled batches, checkpoint blobs (a program, not a test).
add_executable(bench_replay_buffer bench/bench_replay_buffer.cpp)
target_link_libraries(bench_replay_buffer quadruped_mpo_core)
install(TARGETS bench_replay_buffer RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS quadruped_mpo_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # One gtest binary per test file, each linked against the core library.
  foreach(test_name
      test_layers
      test_mpo_losses
      test_mpo_learner
      test_mirror_augmentation
      test_checkpoint
      test_mpo_config
      test_replay_buffer
      test_n_step_adder
      )
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/${test_name}.cpp)
      catkin_add_gtest(${test_name} test/${test_name}.cpp)
      target_link_libraries(${test_name} quadruped_mpo_core ${GTEST_MAIN_LIBRARIES})
    endif()
  endforeach()
endif()
