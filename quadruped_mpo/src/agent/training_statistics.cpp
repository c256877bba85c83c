#include "quadruped_mpo/agent/training_statistics.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace quadruped_mpo {

const std::vector<std::string>& statisticsColumns() {
  static const std::vector<std::string> columns{
      "gradient_step", "environment_steps", "episode",   "episode_return", "evaluation_return",
      "critic_loss",   "policy_loss",       "kl_mean",   "kl_stddev",      "temperature",
      "q_mean",        "policy_mirror_error", "gradient_steps_per_second",
      "alpha_mean",    "alpha_stddev",      "start_upright", "end_upright",  "evaluation_mean_return",
      "righting_rate", "upright_return", "policy_stddev"};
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
          row.gradient_steps_per_second,
          row.alpha_mean,
          row.alpha_stddev,
          row.start_upright,
          row.end_upright,
          row.evaluation_mean_return,
          row.righting_rate,
          row.upright_return,
          row.policy_stddev};
}

void StatisticsAccumulator::add(const MpoStatistics& s) {
  // A refused update measured nothing worth averaging (its loss was not finite).
  if (s.skipped) return;
  const double values[kFields] = {s.critic_loss, s.policy_loss, s.kl_mean, s.kl_stddev,
                                  s.kl_e_step,   s.temperature, s.alpha_mean, s.alpha_stddev,
                                  s.q_mean,      s.policy_mirror_error,       s.mean_policy_stddev};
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
  row->policy_stddev = mean(10);
  count_ = 0;
  for (double& sum : sums_) sum = 0;
}

std::vector<double> StatisticsAccumulator::state() const {
  std::vector<double> state{static_cast<double>(count_)};
  state.insert(state.end(), sums_, sums_ + kFields);
  return state;
}

namespace {

// A count read back from a double: checked before it is converted (a NaN or a huge value has no
// integer, and converting it would be undefined behaviour).
std::int64_t countFromState(const char* what, double value) {
  if (!(std::isfinite(value) && value >= 0 && value <= 9.0e15 && value == std::floor(value))) {
    throw std::invalid_argument(std::string(what) + " = " + std::to_string(value) +
                                " is not a count (a non-negative integer)");
  }
  return static_cast<std::int64_t>(value);
}

void requireFiniteState(const char* what, double value) {
  if (!std::isfinite(value)) throw std::invalid_argument(std::string(what) + " = " + std::to_string(value) + " is not finite");
}

}  // namespace

bool StatisticsAccumulator::isStateSize(std::size_t size) {
  return size == kFields + 1 || size == kFieldsWithoutPolicyStddev + 1;
}

void StatisticsAccumulator::setState(const std::vector<double>& state) {
  if (!isStateSize(state.size())) {
    throw std::invalid_argument("statistics accumulator state has " + std::to_string(state.size()) +
                                " values, expected " + std::to_string(kFields + 1));
  }
  // The count is converted, so it is checked; the sums are only averaged into the next row, and a
  // NaN among them is what an unmeasured statistic sums to (the mirror error without a mirror, the
  // policy stddev of a state that lacks its sum: the next row's policy_stddev is NaN).
  count_ = countFromState("statistics accumulator count", state[0]);
  for (int i = 0; i < kFields; ++i) {
    const std::size_t k = static_cast<std::size_t>(i) + 1;
    sums_[i] = k < state.size() ? state[k] : std::numeric_limits<double>::quiet_NaN();
  }
}

void EvaluationBlock::add(double episode_return, double start_upright, double end_upright) {
  ++episodes_;
  return_sum_ += episode_return;
  // Without torso_upright (NaN) a start is neither kind: only the mean return counts it.
  if (std::isnan(start_upright)) return;
  if (start_upright < kBackStartUpright) {
    ++back_starts_;
    if (end_upright > kRightedUpright) ++righted_;
  } else {
    ++upright_starts_;
    upright_return_sum_ += episode_return;
  }
}

void EvaluationBlock::take(StatisticsRow* row) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto ratio = [nan](double sum, std::int64_t count) { return count > 0 ? sum / static_cast<double>(count) : nan; };
  row->evaluation_mean_return = ratio(return_sum_, episodes_);
  row->righting_rate = ratio(static_cast<double>(righted_), back_starts_);
  row->upright_return = ratio(upright_return_sum_, upright_starts_);
  *this = EvaluationBlock();
}

std::vector<double> EvaluationBlock::state() const {
  return {static_cast<double>(episodes_),       static_cast<double>(back_starts_), static_cast<double>(righted_),
          static_cast<double>(upright_starts_), return_sum_,                       upright_return_sum_};
}

void EvaluationBlock::setState(const std::vector<double>& state) {
  if (state.size() != 6) {
    throw std::invalid_argument("evaluation block state has " + std::to_string(state.size()) + " values, expected 6");
  }
  EvaluationBlock block;
  block.episodes_ = countFromState("evaluation block episodes", state[0]);
  block.back_starts_ = countFromState("evaluation block back starts", state[1]);
  block.righted_ = countFromState("evaluation block righted back starts", state[2]);
  block.upright_starts_ = countFromState("evaluation block upright starts", state[3]);
  requireFiniteState("evaluation block return sum", state[4]);
  requireFiniteState("evaluation block upright return sum", state[5]);
  block.return_sum_ = state[4];
  block.upright_return_sum_ = state[5];
  if (block.righted_ > block.back_starts_ || block.back_starts_ + block.upright_starts_ > block.episodes_) {
    throw std::invalid_argument("evaluation block state has counts that do not add up");
  }
  *this = block;
}

}  // namespace quadruped_mpo
