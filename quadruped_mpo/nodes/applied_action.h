// Whether a sim step was reached by the learner's own answer to the step before it: the sim says
// what it applied (EnvStep's applied_by, applied_step_index, applied_action) and the learner
// compares it with what it sent. A step reached otherwise (a command by hand, a step service call,
// a paced sim's held or late answer, another node's Action) stores no transition
// (StepInfo::foreign_action). ROS-free: the learner node and the bag feed decide alike.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace quadruped_mpo_node {

// EnvStep's APPLIED_* constants.
enum class AppliedBy : std::uint8_t { kNone = 0, kAction = 1, kCommand = 2, kStep = 3 };

// Empty when the step was reached by an Action answering answered_step with exactly the values
// of answer (the learner's answer to the step before); else what reached it, for the log.
std::string foreignAnswer(std::uint8_t applied_by, std::uint32_t applied_step_index,
                          const std::vector<double>& applied_action, std::uint32_t answered_step,
                          const std::vector<double>& answer);

}  // namespace quadruped_mpo_node
