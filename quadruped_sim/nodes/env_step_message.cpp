#include "env_step_message.h"

namespace quadruped_sim {

std::string endReasonText(const TimeStep& step) {
  switch (step.end_reason) {
    case EndReason::kNone: return "";
    case EndReason::kTimeLimit: return "time_limit";
    case EndReason::kDiverged: return "diverged: " + step.message;
  }
  return "unknown";
}

void toEnvStepMsg(const TimeStep& step, uint64_t episode_id, uint64_t seed, const ros::Time& stamp,
                  quadruped_msgs::EnvStep* msg) {
  msg->header.stamp = stamp;
  msg->episode_id = episode_id;
  msg->step_index = static_cast<uint32_t>(step.step_index);
  msg->observation.assign(step.observation.begin(), step.observation.end());
  msg->reward = step.reward;
  msg->discount = step.discount;
  msg->first = step.first;
  msg->last = step.last;
  msg->truncated = step.truncated;
  msg->end_reason = endReasonText(step);
  msg->seed = seed;
}

quadruped_msgs::ObservationLayout toObservationLayoutMsg(const ObservationLayout& layout) {
  quadruped_msgs::ObservationLayout msg;
  for (const LayoutEntry& entry : layout) msg.names.push_back(entryName(entry));
  for (const LayoutBlock& block : layoutBlocks(layout)) {
    msg.blocks.push_back(block.name);
    msg.block_begin.push_back(static_cast<uint32_t>(block.begin));
    msg.block_end.push_back(static_cast<uint32_t>(block.end));
  }
  return msg;
}

}  // namespace quadruped_sim
