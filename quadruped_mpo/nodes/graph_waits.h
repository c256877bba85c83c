// The learner node's waits for the graph around it: spinning a callback queue until a condition
// holds (saying every few seconds what it waits for), and the mirror map of the symmetry node.
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "quadruped_mpo/core/mirror_augmentation.h"
#include "sim_channel.h"

namespace quadruped_mpo_node {

// Spins queue until done() holds, ROS stops or stop is set; every period seconds (wall) logs
// "<node name>: waiting for <what>". Returns done().
template <typename Done>
bool waitFor(ros::CallbackQueue* queue, const std::atomic<bool>& stop, Done done, double period,
             const std::string& what) {
  ros::WallTime next_message = ros::WallTime::now() + ros::WallDuration(period);
  while (!done() && ros::ok() && !stop) {
    queue->callAvailable(ros::WallDuration(0.05));
    if (ros::WallTime::now() >= next_message && !done()) {
      ROS_INFO("%s: waiting for %s", ros::this_node::getName().c_str(), what.c_str());
      next_message = ros::WallTime::now() + ros::WallDuration(period);
    }
  }
  return done();
}

// Waits for each sim's reset service (every episode starts with one), then for a step on its topic
// (a latched step arrives once connected), then for action_listeners subscribers to its actions
// (a lockstep sim would wait forever for a lost first answer). Returns early when stop is set.
void waitForSims(const std::vector<std::unique_ptr<SimChannel>>& sims, std::uint32_t action_listeners,
                 const std::atomic<bool>& stop);

// Waits on topic (relative to nh) for a mirror map that fits the learner's sizes; a map that does
// not is refused with an error naming its publisher, and the wait goes on. Empty when ROS stopped
// or stop was set first.
std::optional<quadruped_mpo::MpoMirror> waitForMirrorMap(const ros::NodeHandle& nh, const std::string& topic,
                                                         int observation_dim, int action_dim,
                                                         const std::atomic<bool>& stop);

}  // namespace quadruped_mpo_node
