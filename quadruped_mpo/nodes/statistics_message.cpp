#include "statistics_message.h"

#include <cstdint>

namespace quadruped_mpo_node {

quadruped_msgs::LearnerStatistics statisticsMessage(const quadruped_mpo::StatisticsRow& row, const std::string& condition,
                                                    double episode_return, double evaluation_return,
                                                    std::int64_t interrupted_episodes, const SimFaults& faults) {
  quadruped_msgs::LearnerStatistics msg;
  msg.condition = condition;
  msg.gradient_steps = static_cast<std::uint64_t>(row.gradient_step);
  msg.environment_steps = static_cast<std::uint64_t>(row.environment_steps);
  msg.episodes = static_cast<std::uint64_t>(row.episode);
  msg.episode_return = episode_return;
  msg.evaluation_return = evaluation_return;
  msg.critic_loss = row.critic_loss;
  msg.policy_loss = row.policy_loss;
  msg.kl_mean = row.kl_mean;
  msg.kl_stddev = row.kl_stddev;
  msg.kl_e_step = row.kl_e_step;
  msg.temperature = row.temperature;
  msg.alpha_mean = row.alpha_mean;
  msg.alpha_stddev = row.alpha_stddev;
  msg.q_mean = row.q_mean;
  msg.policy_mirror_error = row.policy_mirror_error;
  msg.righting_rate = row.righting_rate;
  msg.upright_return = row.upright_return;
  msg.gradient_steps_per_second = row.gradient_steps_per_second;
  msg.replay_size = static_cast<std::uint64_t>(row.replay_size);
  msg.skipped_updates = static_cast<std::uint64_t>(row.skipped_updates);
  msg.foreign_steps = static_cast<std::uint64_t>(row.foreign_steps);
  msg.interrupted_episodes = static_cast<std::uint64_t>(interrupted_episodes);
  msg.sim_timeouts = faults.timeouts;
  msg.sim_failed_resets = faults.failed_resets;
  msg.sim_restarts = faults.restarts;
  msg.sim_broken_episodes = faults.broken_episodes;
  return msg;
}

}  // namespace quadruped_mpo_node
