#include "quadruped_mpo/training_statistics.h"

#include <limits>
#include <stdexcept>

namespace quadruped_mpo {

const std::vector<std::string>& statisticsColumns() {
  static const std::vector<std::string> columns{
      "gradient_step", "environment_steps", "episode",   "episode_return", "evaluation_return",
      "critic_loss",   "policy_loss",       "kl_mean",   "kl_stddev",      "temperature",
      "q_mean",        "policy_mirror_error", "gradient_steps_per_second"};
  return columns;
}

std::vector<double> statisticsValues(const StatisticsRow& row) {
  return {static_cast<double>(row.gradient_step),
          static_cast<double>(row.environment_steps),
          static_cast<double>(row.episode),
          row.episode_return,
          row.evaluation_return,
          row.critic_loss,
          row.policy_loss,
          row.kl_mean,
          row.kl_stddev,
          row.temperature,
          row.q_mean,
          row.policy_mirror_error,
          row.gradient_steps_per_second};
}

void StatisticsAccumulator::add(const MpoStatistics& s) {
  // A refused update measured nothing worth averaging (its loss was not finite).
  if (s.skipped) return;
  const double values[kFields] = {s.critic_loss, s.policy_loss, s.kl_mean,      s.kl_stddev,    s.e_step_kl,
                                  s.temperature, s.alpha_mean,  s.alpha_stddev, s.mean_q,       s.mirror_error};
  for (int i = 0; i < kFields; ++i) sums_[i] += values[i];
  ++count_;
}

void StatisticsAccumulator::take(StatisticsRow* row) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto mean = [&](int i) { return count_ > 0 ? sums_[i] / static_cast<double>(count_) : nan; };
  row->critic_loss = mean(0);
  row->policy_loss = mean(1);
  row->kl_mean = mean(2);
  row->kl_stddev = mean(3);
  row->kl_e_step = mean(4);
  row->temperature = mean(5);
  row->alpha_mean = mean(6);
  row->alpha_stddev = mean(7);
  row->q_mean = mean(8);
  row->policy_mirror_error = mean(9);
  count_ = 0;
  for (double& sum : sums_) sum = 0;
}

std::vector<double> StatisticsAccumulator::state() const {
  std::vector<double> state{static_cast<double>(count_)};
  state.insert(state.end(), sums_, sums_ + kFields);
  return state;
}

void StatisticsAccumulator::setState(const std::vector<double>& state) {
  if (state.size() != kFields + 1) {
    throw std::invalid_argument("statistics accumulator state has " + std::to_string(state.size()) +
                                " values, expected " + std::to_string(kFields + 1));
  }
  count_ = static_cast<std::int64_t>(state[0]);
  for (int i = 0; i < kFields; ++i) sums_[i] = state[static_cast<size_t>(i) + 1];
}

}  // namespace quadruped_mpo
