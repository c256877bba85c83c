// The agent's learning-curve rows: the learner's statistics summed between rows, the running
// evaluation block, and the finished rows not yet taken (one per finished episode).
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>

#include "quadruped_mpo/agent/training_statistics.h"

namespace quadruped_mpo {

class StatisticsLog {
 public:
  StatisticsLog() : row_time_(std::chrono::steady_clock::now()) {}

  // One gradient step's statistics, into the next row's means.
  void addUpdate(const MpoStatistics& stats) { accumulator_.add(stats); }
  // One finished evaluation episode, into the running block.
  void addEvaluation(double episode_return, double start_upright, double end_upright) {
    block_.add(episode_return, start_upright, end_upright);
  }
  // The running block's summary into row (its last episode's), and a new block.
  void closeBlock(StatisticsRow* row) { block_.take(row); }
  // The means since the previous row into row, and new sums.
  void takeMeans(StatisticsRow* row) { accumulator_.take(row); }
  // Queues a finished row, with the gradient steps per second of wall time since the previous one.
  void push(StatisticsRow row);
  // The oldest queued row; false when none.
  bool pop(StatisticsRow* row);
  // The means and rate so far into row, without ending them (periodic ROS statistics).
  void peek(StatisticsRow* row) const;

  // Checkpoints: the sums and the block; restore() starts a new row at gradient_step and drops the
  // queue.
  const StatisticsAccumulator& accumulator() const { return accumulator_; }
  const EvaluationBlock& block() const { return block_; }
  void restore(const StatisticsAccumulator& accumulator, const EvaluationBlock& block, std::int64_t gradient_step);

 private:
  // Gradient steps per second since the previous row (NaN without updates).
  double rate(std::int64_t gradient_step, std::chrono::steady_clock::time_point now) const;

  StatisticsAccumulator accumulator_;
  EvaluationBlock block_;
  std::deque<StatisticsRow> rows_;
  // Wall time and gradient step of the previous row (not checkpointed).
  std::chrono::steady_clock::time_point row_time_;
  std::int64_t row_gradient_step_ = 0;
};

}  // namespace quadruped_mpo
