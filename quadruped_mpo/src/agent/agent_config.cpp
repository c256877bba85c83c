#include "quadruped_mpo/agent/agent_config.h"

#include "quadruped_mpo/agent/agent_fields.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quadruped_mpo {

LearnerSchedule parseLearnerSchedule(const std::string& name) {
  if (name == "lockstep") return LearnerSchedule::kLockstep;
  if (name == "free") return LearnerSchedule::kFreeRunning;
  if (name == "pipelined") return LearnerSchedule::kPipelined;
  throw std::invalid_argument("learner schedule '" + name + "' is unknown: expected lockstep, pipelined or free");
}

const char* toString(LearnerSchedule schedule) {
  switch (schedule) {
    case LearnerSchedule::kLockstep: return "lockstep";
    case LearnerSchedule::kPipelined: return "pipelined";
    case LearnerSchedule::kFreeRunning: return "free";
  }
  return "lockstep";
}

void AgentConfig::validate() const {
  mpo.validate();
  // Each own field on its own, by the check the table declares for it.
  forEachAgentOwnField(*this, [](const FieldInfo& info, const auto& value) {
    const std::string why = fieldCheckFailure(info.check, value);
    if (why.empty()) return;
    std::ostringstream message;
    message << "AgentConfig." << info.name << " = " << value << " is invalid: " << why;
    throw std::invalid_argument(message.str());
  });
  // Across fields. The ratio is bounded: the count of updates due is this ratio times a step
  // count, converted to an integer.
  if (learner_steps_per_env_step > kMaxLearnerStepsPerEnvStep) {
    std::ostringstream message;
    message << "AgentConfig.learner_steps_per_env_step = " << learner_steps_per_env_step
            << " is invalid: must be in (0, " << kMaxLearnerStepsPerEnvStep << "]";
    throw std::invalid_argument(message.str());
  }
  if (action_repeat > kMaxActionRepeat) {
    throw std::invalid_argument("AgentConfig.action_repeat = " + std::to_string(action_repeat) +
                                " is invalid: must be in [1, " + std::to_string(kMaxActionRepeat) + "]");
  }
  // The pipelined schedule draws a round's batches before its updates set their priorities.
  if (mpo.priority_exponent > 0.0f && schedule == LearnerSchedule::kPipelined) {
    throw std::invalid_argument("AgentConfig.mpo.priority_exponent = " + fieldText(mpo.priority_exponent) +
                                " is invalid with the pipelined schedule (it draws a round's batches before the "
                                "updates that set their priorities): use lockstep or free");
  }
  if (upright_index < -1 || upright_index >= mpo.observation_dim) {
    throw std::invalid_argument("AgentConfig.upright_index = " + std::to_string(upright_index) +
                                " is invalid: must be -1 (none) or an index of the observation (< " +
                                std::to_string(mpo.observation_dim) + ")");
  }
}

std::string describe(const AgentConfig& config) {
  // The mpo fields first, prefixed, so that one listing names every hyper-parameter of a run.
  std::string text;
  std::istringstream mpo_lines(describe(config.mpo));
  for (std::string line; std::getline(mpo_lines, line);) text += "mpo." + line + "\n";
  forEachAgentOwnField(config, [&text](const FieldInfo& info, const auto& field) {
    text += std::string(info.name) + "=" + fieldText(field) + "\n";
  });
  text += std::string("schedule=") + toString(config.schedule) + "\n";
  return text;
}

}  // namespace quadruped_mpo
