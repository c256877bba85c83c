#include "quadruped_mpo/agent/learner_thread.h"

#include <chrono>
#include <stdexcept>
#include <string>

namespace quadruped_mpo {

LearnerThread::LearnerThread(Agent* agent) : agent_(agent) {
  if (agent_->config().schedule != LearnerSchedule::kFreeRunning) {
    throw std::logic_error(std::string("LearnerThread: the agent's schedule is ") + toString(agent_->config().schedule) +
                           " (observe() runs its updates)");
  }
  thread_ = std::thread([this] {
    while (!stop_) {
      // Before the replay holds min_replay_size transitions there is nothing to learn from yet.
      if (!agent_->learnerStep()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
}

void LearnerThread::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

}  // namespace quadruped_mpo
