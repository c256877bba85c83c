cmake_minimum_required(VERSION 3.10)
project(quadruped_common)

# roscpp only for quadruped_param_reader, the nodes' parameter reader (ROS glue apart).
find_package(catkin REQUIRED COMPONENTS roscpp)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME} quadruped_param_reader
  CATKIN_DEPENDS roscpp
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

# ROS glue: the nodes' one parameter reader (strict types, each value logged, unknown parameters
# warned), which reads their parameter tables (param_table.h); their one main() is node_main.h.
add_library(quadruped_param_reader src/param_reader.cpp)
# roscpp's headers are the nodes' own (each adds catkin_INCLUDE_DIRS), not exported from here.
target_include_directories(quadruped_param_reader PUBLIC include)
target_include_directories(quadruped_param_reader SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(quadruped_param_reader PUBLIC ${catkin_LIBRARIES})
target_compile_features(quadruped_param_reader PUBLIC cxx_std_17)

install(TARGETS ${PROJECT_NAME} quadruped_param_reader
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_quadruped_common test/test_atomic_file.cpp test/test_csv_writer.cpp test/test_param_summary.cpp
    test/test_param_table.cpp)
  target_link_libraries(test_quadruped_common ${PROJECT_NAME} ${GTEST_MAIN_LIBRARIES})
endif()
