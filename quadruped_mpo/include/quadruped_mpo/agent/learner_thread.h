// The free-running schedule's learner: a thread that runs Agent::learnerStep() until stopped,
// while the owner's thread acts (Agent::observe acts with a snapshot of the policy, so it never
// waits for an update). ROS-free: the learner node beside paced sims starts one.
#pragma once

#include <atomic>
#include <thread>

#include "quadruped_mpo/agent/agent.h"

namespace quadruped_mpo {

class LearnerThread {
 public:
  // Starts stepping agent (whose schedule must be the free-running one; std::logic_error otherwise).
  explicit LearnerThread(Agent* agent);
  ~LearnerThread() { stop(); }
  LearnerThread(const LearnerThread&) = delete;
  LearnerThread& operator=(const LearnerThread&) = delete;

  // Waits for the update in progress; idempotent.
  void stop();

 private:
  Agent* agent_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace quadruped_mpo
