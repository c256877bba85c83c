// ros_controllers style parameters: private, with a default, and the value taken is logged.
#pragma once

#include <ros/ros.h>

#include <sstream>
#include <string>

namespace quadruped_sim {

// Reads ~name into *value (which holds the default) and logs "<node>: ~name = value".
template <typename T>
void loggedParam(ros::NodeHandle& pnh, const char* node, const std::string& name, T* value) {
  pnh.param(name, *value, *value);
  std::ostringstream text;
  text << std::boolalpha << *value;
  ROS_INFO("%s: ~%s = %s", node, name.c_str(), text.str().c_str());
}

}  // namespace quadruped_sim
