cmake_minimum_required(VERSION 3.10)
project(quadruped_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs)

add_message_files(FILES
  Action.msg
  EnvStep.msg
  LearnerStatistics.msg
  MirrorMap.msg
  ObservationLayout.msg
  RefusedActions.msg
)
add_service_files(FILES
  Reset.srv
  Step.srv
)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs)
