// The lockstep update schedule, Acme's rate limiter in its simplest form: after each training step
// taken with the replay ready, the gradient steps due so that updates per ready step stays at the
// configured ratio. Counting in integers (floor of ratio * steps) keeps a long run from drifting.
#pragma once

#include <cstdint>
#include <string>

namespace quadruped_mpo {

class UpdateSchedule {
 public:
  // ratio: gradient steps per environment step (AgentConfig::learner_steps_per_env_step).
  explicit UpdateSchedule(double ratio) : ratio_(ratio) {}

  // One training step: counted as ready when the replay could be sampled at it.
  void countStep(bool replay_ready) {
    if (replay_ready) ++ready_steps_;
  }
  // The gradient steps due now (lockstep), counted as run.
  std::int64_t takeDue();

  std::int64_t readySteps() const { return ready_steps_; }
  std::int64_t scheduledUpdates() const { return scheduled_updates_; }

  // A lockstep checkpoint's counters: the updates run must be those the schedule gives for its
  // ready steps (a forged pair could make the first step run for ever). Returns what is wrong, ""
  // when they agree; the schedule is unchanged either way.
  std::string check(std::int64_t ready_steps, std::int64_t scheduled_updates) const;
  void restore(std::int64_t ready_steps, std::int64_t scheduled_updates) {
    ready_steps_ = ready_steps;
    scheduled_updates_ = scheduled_updates;
  }

 private:
  // The updates due after `ready_steps` ready steps, or -1 when that exceeds any integer.
  std::int64_t dueAfter(std::int64_t ready_steps) const;

  double ratio_;
  std::int64_t ready_steps_ = 0;        // training steps taken with the replay ready
  std::int64_t scheduled_updates_ = 0;  // lockstep updates run for those steps
};

}  // namespace quadruped_mpo
