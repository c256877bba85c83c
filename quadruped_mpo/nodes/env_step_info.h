// The flags and reward of a bundled sim step as the Agent takes them (live in the learner node,
// recorded in train_from_bag).
#pragma once

#include <quadruped_msgs/EnvStep.h>

#include "quadruped_mpo/agent/agent.h"

namespace quadruped_mpo_node {

inline quadruped_mpo::StepInfo stepInfo(const quadruped_msgs::EnvStep& msg) {
  quadruped_mpo::StepInfo info;
  info.reward = msg.reward;
  info.discount = msg.discount;
  info.first = msg.first;
  info.last = msg.last;
  info.truncated = msg.truncated;
  return info;
}

}  // namespace quadruped_mpo_node
