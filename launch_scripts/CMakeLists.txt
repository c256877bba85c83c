cmake_minimum_required(VERSION 3.10)
project(quadruped_launch)

find_package(catkin REQUIRED)
# What the rostests of the sim node build against (catkin wants every find_package before catkin_package).
if(CATKIN_ENABLE_TESTING)
  find_package(catkin REQUIRED COMPONENTS
    geometry_msgs nav_msgs quadruped_mpo quadruped_msgs quadruped_sim quadruped_symmetry rosbag roscpp rosgraph_msgs rostest sensor_msgs std_srvs
    tf2_eigen tf2_msgs tf2_ros xmlrpcpp)
endif()
catkin_package()

install(DIRECTORY launch rviz config
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# The README's scripts work on a source checkout (they build it); they are not installed.
# roslaunch with the exit status of its nodes (roslaunch exits 0 when a required node fails).
catkin_install_python(PROGRAMS scripts/roslaunch_checked.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---------------------------------------------------------------------------------------------
# rostests of the sim node (sim.launch, record.launch; test nodes drive quadruped_sim's sim_node)
# ---------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  # hztest/publishtest on a paced sim
  add_rostest(test/sim_paced_hz.test)
  # gtest nodes: a full lockstep episode against the library, refused actions and services, two
  # namespaced sims, a recorded bag read back, the sim by hand, its live settings (dynparam)
  foreach(sim_test sim_lockstep_episode sim_bad_actions sim_two_namespaces sim_record sim_by_hand sim_reconfigure)
    add_rostest_gtest(test_${sim_test} test/${sim_test}.test test/test_${sim_test}.cpp)
    target_include_directories(test_${sim_test} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(test_${sim_test} ${catkin_LIBRARIES} ${GTEST_LIBRARIES})
    add_dependencies(test_${sim_test} ${catkin_EXPORTED_TARGETS})
    # The nodes under test are built with the test (one workspace; absent in an isolated build).
    foreach(node sim_node lockstep_driver symmetry_node)
      if(TARGET ${node})
        add_dependencies(test_${sim_test} ${node})
      endif()
    endforeach()
  endforeach()
endif()

# The suite without a master, as a user reads it: each node's --help, each launch file's documented
# arguments (roslaunch --ros-args), what train.launch refuses and passes on (--dump-params, --nodes),
# and catkin_lint on every package.
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_launch_files test/test_launch_files.cpp TIMEOUT 300)
  target_link_libraries(test_launch_files ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_launch_files PRIVATE
    QUADRUPED_DEVEL_LIB="${CATKIN_DEVEL_PREFIX}/lib"
    QUADRUPED_LAUNCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}/launch"
    QUADRUPED_SOURCE_ROOT="${CMAKE_CURRENT_SOURCE_DIR}/..")
  foreach(node sim_node lockstep_driver symmetry_node train_move)
    if(TARGET ${node})
      add_dependencies(test_launch_files ${node})
    endif()
  endforeach()
endif()

# ---------------------------------------------------------------------------------------------
# rostests of the symmetry node (symmetry.launch; test nodes compare with quadruped_move_mirror)
# ---------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  # symmetry_node alone, fed by the test; symmetry.launch on the paced sim
  foreach(symmetry_test symmetry_node symmetry_sim)
    add_rostest_gtest(test_${symmetry_test} test/${symmetry_test}.test test/test_${symmetry_test}.cpp)
    target_include_directories(test_${symmetry_test} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(test_${symmetry_test} ${catkin_LIBRARIES} ${GTEST_LIBRARIES})
    add_dependencies(test_${symmetry_test} ${catkin_EXPORTED_TARGETS})
    # The nodes under test and the library compared with, built with the test.
    foreach(dependency symmetry_node sim_node quadruped_move_mirror)
      if(TARGET ${dependency})
        add_dependencies(test_${symmetry_test} ${dependency})
      endif()
    endforeach()
  endforeach()
endif()

# ---------------------------------------------------------------------------------------------
# rostests of the learner node (train.launch, learner.launch; test nodes compare the graph's run
# with quadruped_mpo's in-process runner)
# ---------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  # a lockstep run with checkpoint, in-process equality and resume; two sims; a refused mirror map;
  # a learner and a sim killed mid-training; training from a recorded bag
  foreach(learner_test learner_lockstep learner_two_sims learner_bad_mirror learner_faults learner_from_bag
      learner_by_hand)
    add_rostest_gtest(test_${learner_test} test/${learner_test}.test test/test_${learner_test}.cpp)
    target_include_directories(test_${learner_test} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(test_${learner_test} ${catkin_LIBRARIES} ${GTEST_LIBRARIES})
    add_dependencies(test_${learner_test} ${catkin_EXPORTED_TARGETS})
    # The nodes under test, built with the test.
    foreach(dependency learner_node sim_node symmetry_node train_from_bag)
      if(TARGET ${dependency})
        add_dependencies(test_${learner_test} ${dependency})
      endif()
    endforeach()
  endforeach()
  # learner_lockstep's checks on the pipelined schedule, by the same test node.
  add_rostest(test/learner_pipelined.test DEPENDENCIES test_learner_lockstep)
endif()

# ---------------------------------------------------------------------------------------------
# The training graph across two hosts: two network namespaces made by the test stand
# for the README's machines A (master, learner, symmetry node: train.launch remote_sims:=simb)
# and B (sim.launch ns:=simb), joined by a veth pair (two_hosts.h). test_learner_two_hosts: the
# graph works across them; test_learner_network_faults: the link down for 20 s, 10% loss with
# 50 ms delay, host B stopped and started again, Ctrl-C while host B is out of reach (about 2 min
# in all: four graphs, one outage of 20 s). Plain gtests, not rostests: rostest's master would be
# outside the namespaces. Skipped, saying why, where namespaces cannot be made.
# ---------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  foreach(host_test learner_two_hosts:240 learner_network_faults:420)
    string(REPLACE ":" ";" host_test_parts ${host_test})
    list(GET host_test_parts 0 host_test_name)
    list(GET host_test_parts 1 host_test_timeout)
    catkin_add_gtest(test_${host_test_name} test/test_${host_test_name}.cpp TIMEOUT ${host_test_timeout})
    target_include_directories(test_${host_test_name} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(test_${host_test_name} ${catkin_LIBRARIES} ${GTEST_MAIN_LIBRARIES})
    add_dependencies(test_${host_test_name} ${catkin_EXPORTED_TARGETS})
    target_compile_definitions(test_${host_test_name} PRIVATE LOSSY_LINK_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/test/lossy_link.py")
    # The nodes the launch files start, built with the test.
    foreach(dependency learner_node sim_node symmetry_node)
      if(TARGET ${dependency})
        add_dependencies(test_${host_test_name} ${dependency})
      endif()
    endforeach()
  endforeach()
endif()
