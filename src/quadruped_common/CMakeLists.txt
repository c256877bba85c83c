cmake_minimum_required(VERSION 3.10)
project(quadruped_common)

find_package(catkin REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
)

# ROS-free library: atomic file writes, checksums, CSV, seeded streams, binary framing.
add_library(${PROJECT_NAME}
  src/atomic_file.cpp
  src/crc32.cpp
  src/csv_writer.cpp
  src/seeds.cpp
)
target_include_directories(${PROJECT_NAME} PUBLIC include)
target_compile_features(${PROJECT_NAME} PUBLIC cxx_std_17)

install(TARGETS ${PROJECT_NAME}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_quadruped_common test/test_atomic_file.cpp test/test_csv_writer.cpp)
  target_link_libraries(test_quadruped_common ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
endif()
