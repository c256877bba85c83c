// Seeded sequences of the sim node and its drivers: one reset seed per episode, and a
// reproducible stream of actions. Both are pure functions of their seed, so a test can replay
// what went over ROS with the library in-process.
#pragma once

#include <cstdint>
#include <vector>

#include "quadruped_common/seeds.h"

namespace quadruped_sim {

// The reset seed of episode episode_id of a sim started with base_seed (quadruped_common's, which
// the learner uses too without depending on the simulator).
using quadruped_common::episodeSeed;

// Actions with entries uniform in [low, high), the same on every platform (no std::
// distribution, whose output the standard leaves to the implementation).
class SeededActions {
 public:
  // Throws std::invalid_argument for a non-positive size or low >= high (or a non-finite bound).
  SeededActions(uint64_t seed, int size, double low = -1.0, double high = 1.0);

  // Writes the next action to out (size() values).
  void next(double* out);
  std::vector<double> next();

  int size() const { return size_; }

 private:
  uint64_t state_;
  int size_;
  double low_;
  double high_;
};

}  // namespace quadruped_sim
