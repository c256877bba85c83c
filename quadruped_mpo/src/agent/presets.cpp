#include "quadruped_mpo/presets.h"

#include <stdexcept>

namespace quadruped_mpo {

namespace {

// The paper's MPO: every field that the project's defaults changed, set back.
AgentConfig paperConfig() {
  AgentConfig config;
  MpoConfig& mpo = config.mpo;
  mpo.policy_layers = {256, 256, 256};
  mpo.critic_layers = {512, 512, 256};
  mpo.policy_learning_rate = 1e-4f;
  mpo.critic_learning_rate = 1e-4f;
  mpo.epsilon_mean = 2.5e-3f;
  mpo.divide_epsilon_mean_by_action_dim = false;
  mpo.target_update_period = 250;
  // Acme's samples_per_insert (1/8 at batch 256), the project's default until 2026-12-18. The
  // paper's own learner ran free, data-limited by its actor's pace, at no fixed ratio.
  mpo.samples_per_insert = 32.0f;
  return config;
}

}  // namespace

const std::vector<std::string>& presetNames() {
  static const std::vector<std::string> names{"default", "paper"};
  return names;
}

AgentConfig presetConfig(const std::string& name) {
  if (name == "default") return AgentConfig();
  if (name == "paper") return paperConfig();
  std::string known;
  for (const std::string& n : presetNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("preset '" + name + "' is unknown: expected one of " + known);
}

}  // namespace quadruped_mpo
