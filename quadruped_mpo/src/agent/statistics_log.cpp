#include "quadruped_mpo/agent/statistics_log.h"

#include <limits>

namespace quadruped_mpo {

double StatisticsLog::rate(std::int64_t gradient_step, std::chrono::steady_clock::time_point now) const {
  const double seconds = std::chrono::duration<double>(now - row_time_).count();
  const std::int64_t updates = gradient_step - row_gradient_step_;
  return (updates > 0 && seconds > 0) ? static_cast<double>(updates) / seconds
                                      : std::numeric_limits<double>::quiet_NaN();
}

void StatisticsLog::push(StatisticsRow row) {
  const auto now = std::chrono::steady_clock::now();
  row.gradient_steps_per_second = rate(row.gradient_step, now);
  row_time_ = now;
  row_gradient_step_ = row.gradient_step;
  rows_.push_back(row);
}

bool StatisticsLog::pop(StatisticsRow* row) {
  if (rows_.empty()) return false;
  *row = rows_.front();
  rows_.pop_front();
  return true;
}

void StatisticsLog::peek(StatisticsRow* row) const {
  StatisticsAccumulator copy = accumulator_;
  copy.take(row);
  row->gradient_steps_per_second = rate(row->gradient_step, std::chrono::steady_clock::now());
}

void StatisticsLog::restore(const StatisticsAccumulator& accumulator, const EvaluationBlock& block,
                            std::int64_t gradient_step) {
  accumulator_ = accumulator;
  block_ = block;
  rows_.clear();
  row_time_ = std::chrono::steady_clock::now();
  row_gradient_step_ = gradient_step;
}

}  // namespace quadruped_mpo
