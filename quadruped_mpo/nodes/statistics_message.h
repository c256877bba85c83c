// A statistics row as the learner node publishes it (quadruped_msgs/LearnerStatistics): the same
// names as the learning curve's columns (training_statistics.h), one vocabulary from the learner
// to the CSV and the message. ROS-free (the message type only); the node stamps it.
#pragma once

#include <quadruped_msgs/LearnerStatistics.h>

#include <cstdint>
#include <string>

#include "quadruped_mpo/agent/training_statistics.h"
#include "sim_watch.h"

namespace quadruped_mpo_node {

// episode_return / evaluation_return: the run's last training return and last evaluation block
// mean (TrainingRun), which a row alone does not carry between blocks; interrupted_episodes (the
// agent's) and faults (the sims') neither.
quadruped_msgs::LearnerStatistics statisticsMessage(const quadruped_mpo::StatisticsRow& row, const std::string& condition,
                                                    double episode_return, double evaluation_return,
                                                    std::int64_t interrupted_episodes = 0, const SimFaults& faults = {});

}  // namespace quadruped_mpo_node
