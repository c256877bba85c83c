// The library's TimeStep as the bundled quadruped_msgs/EnvStep (observation narrowed to float32), and
// its observation layout as quadruped_msgs/ObservationLayout.
#pragma once

#include <quadruped_msgs/EnvStep.h>
#include <quadruped_msgs/ObservationLayout.h>
#include <ros/time.h>

#include <cstdint>
#include <string>

#include "quadruped_sim/move_env.h"

namespace quadruped_sim {

// "", "time_limit" or "diverged: <message>", as EnvStep.end_reason documents.
std::string endReasonText(const TimeStep& step);

// Fills msg from step; episode_id and seed say which episode it belongs to.
void toEnvStepMsg(const TimeStep& step, uint64_t episode_id, uint64_t seed, const ros::Time& stamp,
                  quadruped_msgs::EnvStep* msg);

// Every entry's name (entryName) and the blocks' index ranges.
quadruped_msgs::ObservationLayout toObservationLayoutMsg(const ObservationLayout& layout);

}  // namespace quadruped_sim
