#include "applied_action.h"

#include <quadruped_msgs/EnvStep.h>

namespace quadruped_mpo_node {

static_assert(static_cast<std::uint8_t>(AppliedBy::kNone) == quadruped_msgs::EnvStep::APPLIED_NONE, "EnvStep");
static_assert(static_cast<std::uint8_t>(AppliedBy::kAction) == quadruped_msgs::EnvStep::APPLIED_ACTION, "EnvStep");
static_assert(static_cast<std::uint8_t>(AppliedBy::kCommand) == quadruped_msgs::EnvStep::APPLIED_COMMAND, "EnvStep");
static_assert(static_cast<std::uint8_t>(AppliedBy::kStep) == quadruped_msgs::EnvStep::APPLIED_STEP, "EnvStep");

std::string foreignAnswer(std::uint8_t applied_by, std::uint32_t applied_step_index,
                          const std::vector<double>& applied_action, std::uint32_t answered_step,
                          const std::vector<double>& answer) {
  switch (static_cast<AppliedBy>(applied_by)) {
    case AppliedBy::kNone: return "no action (a paced sim's zeros before the first answer of the episode)";
    case AppliedBy::kCommand: return "a command (std_msgs/Float64MultiArray on command, by hand)";
    case AppliedBy::kStep: return "a call of the step service";
    case AppliedBy::kAction:
      if (applied_step_index != answered_step) {
        return "the Action answering step " + std::to_string(applied_step_index) + ", not the learner's answer to step " +
               std::to_string(answered_step) + " (a paced sim held an older answer)";
      }
      if (applied_action != answer) return "an Action with other values than the learner's (another node answers this sim)";
      return {};
  }
  return "an unknown applied_by " + std::to_string(applied_by);
}

}  // namespace quadruped_mpo_node
