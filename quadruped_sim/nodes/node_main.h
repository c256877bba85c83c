// main() of a node class: init, construct from (nh, private nh), spin. A constructor that throws
// (a bad parameter, a missing model) ends the node with the reason as a fatal log line.
#pragma once

#include <ros/ros.h>

#include <exception>
#include <memory>

namespace quadruped_sim {

template <typename Node>
int runNode(int argc, char** argv, const char* name) {
  ros::init(argc, argv, name);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::unique_ptr<Node> node;
  try {
    node = std::make_unique<Node>(nh, pnh);
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", name, e.what());
    return 1;
  }
  ros::spin();
  return 0;
}

}  // namespace quadruped_sim
