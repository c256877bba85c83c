// Named settings of a whole agent. "default" is AgentConfig's own defaults: what the ablation on
// walk picked (README, "Learning the whole task"). "paper" is the MPO the paper ran: DeepMind
// Acme's control-suite defaults (shared/reference/mpo.md: reference networks, Adam 1e-4, the
// per-dimension mean KL bound 2.5e-3 undivided) with the paper's target period of 250.
#pragma once

#include <string>
#include <vector>

#include "quadruped_mpo/agent_config.h"

namespace quadruped_mpo {

// The preset's config; throws std::invalid_argument naming an unknown preset and the known ones.
AgentConfig presetConfig(const std::string& name);

// The names presetConfig knows, in the order the usage lists them.
const std::vector<std::string>& presetNames();

}  // namespace quadruped_mpo
