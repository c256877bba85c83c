// Takes turns between sims for the agent's one running episode: the Agent feeds one n-step adder,
// so with several sims the learner runs one sim's episode at a time, whole, and the others' first
// steps wait (lockstep sims wait for their answer). ROS-free, unit-tested.
#pragma once

#include <deque>

namespace quadruped_mpo_node {

class EpisodeTurns {
 public:
  // sim has a first step to start. True when it may start now (no episode runs, or it is its own
  // turn); otherwise it queues (once) behind the sims already waiting.
  bool request(int sim);
  // The turn's episode is over. Returns the next waiting sim, whose turn it is now, or -1.
  int release();
  // sim's waiting first step is void (its sim moved on): it leaves the queue.
  void withdraw(int sim);

  int owner() const { return owner_; }
  bool waiting(int sim) const;

 private:
  int owner_ = -1;
  std::deque<int> queue_;
};

}  // namespace quadruped_mpo_node
