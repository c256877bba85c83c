cmake_minimum_required(VERSION 3.10)
project(quadruped_launch)

find_package(catkin REQUIRED)
catkin_package()

install(DIRECTORY launch rviz
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# The README's scripts work on a source checkout (they build it); they are not installed.
