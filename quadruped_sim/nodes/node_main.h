// main() of a node class: --help, init, construct from (nh, private nh), spin. --help (or -h)
// prints help and exits 0 before ros::init, so no master is contacted. A constructor that throws
// (a bad parameter, a missing model) ends the node with the reason as a fatal log line, exit 1.
#pragma once

#include <ros/ros.h>

#include <cstdio>
#include <exception>
#include <memory>
#include <string>

#include "quadruped_common/node_help.h"

namespace quadruped_sim {

template <typename Node>
int runNode(int argc, char** argv, const char* name, const std::string& help) {
  if (quadruped_common::helpRequested(argc, argv)) {
    std::fputs(help.c_str(), stdout);
    return 0;
  }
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
