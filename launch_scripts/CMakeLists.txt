cmake_minimum_required(VERSION 3.0.2)
project(quadruped_launch)

find_package(catkin REQUIRED)
catkin_package()

install(DIRECTORY launch rviz
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(PROGRAMS scripts/setup.sh scripts/test.sh scripts/train.sh
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/scripts)
install(FILES scripts/debian_packages.txt
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/scripts)
