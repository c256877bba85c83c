// The nodes' one main(): --help, init, construct the node class from (nh, private nh), spin.
// --help (or -h) prints the help and exits 0 before ros::init, so no master is contacted. A
// constructor that throws (a bad parameter, a missing model) ends the node with the reason as one
// fatal log line "<name>: <reason>", exit 1. A node that handles signals itself, or has work to
// do once ROS stops, says so in NodeMainHooks. ROS glue, header-only.
#pragma once

#include <ros/ros.h>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <functional>
#include <memory>
#include <string>

#include "quadruped_common/node_help.h"

namespace quadruped_common {

// Where a node's main differs from the plain one; each hook is optional.
template <typename Node>
struct NodeMainHooks {
  std::uint32_t init_options = 0;             // ros::init's (NoSigintHandler: the node's own handlers)
  std::function<void()> after_init;           // right after ros::init (installing signal handlers)
  std::function<bool()> stop_requested;       // true: a constructor's error came from a stop asked for
                                              // while it waited: logged at INFO, exit 0
  std::function<void(Node&)> after_spin;      // once ROS has stopped (a last save)
};

template <typename Node>
int runNode(int argc, char** argv, const char* name, const std::function<std::string()>& help,
            const NodeMainHooks<Node>& hooks = {}) {
  // --help before ros::init: no master needed.
  if (helpRequested(argc, argv)) {
    std::fputs(help().c_str(), stdout);
    return 0;
  }
  ros::init(argc, argv, name, hooks.init_options);
  if (hooks.after_init) hooks.after_init();
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  // The node, or the reason it cannot run.
  std::unique_ptr<Node> node;
  try {
    node = std::make_unique<Node>(nh, pnh);
  } catch (const std::exception& e) {
    if (hooks.stop_requested && hooks.stop_requested()) {
      ROS_INFO("%s: stopped before it began (%s)", name, e.what());
      return 0;
    }
    ROS_FATAL("%s: %s", name, e.what());
    return 1;
  }
  ros::spin();
  if (hooks.after_spin) hooks.after_spin(*node);
  return 0;
}

}  // namespace quadruped_common
