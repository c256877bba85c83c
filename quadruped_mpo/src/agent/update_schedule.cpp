#include "quadruped_mpo/agent/update_schedule.h"

#include <cmath>

namespace quadruped_mpo {

std::int64_t UpdateSchedule::dueAfter(std::int64_t ready_steps) const {
  // The 1e-9 keeps ratios like 0.5 exact where floating point lands just under an integer.
  const double due = std::floor(ratio_ * static_cast<double>(ready_steps) + 1e-9);
  return due < 9.0e18 ? static_cast<std::int64_t>(due) : -1;
}

std::int64_t UpdateSchedule::takeDue() {
  const std::int64_t due = dueAfter(ready_steps_) - scheduled_updates_;
  if (due <= 0) return 0;
  scheduled_updates_ += due;
  return due;
}

std::string UpdateSchedule::check(std::int64_t ready_steps, std::int64_t scheduled_updates) const {
  // Checked before it is converted: a forged step count times the ratio may exceed any integer.
  const std::int64_t due = dueAfter(ready_steps);
  if (due < 0) return "has " + std::to_string(ready_steps) + " ready steps, more than a run can hold";
  if (scheduled_updates != due) {
    return "has " + std::to_string(scheduled_updates) + " lockstep updates run for " + std::to_string(ready_steps) +
           " ready steps, where the schedule gives " + std::to_string(due);
  }
  return "";
}

}  // namespace quadruped_mpo
