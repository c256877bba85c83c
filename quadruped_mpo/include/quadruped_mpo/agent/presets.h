// Named settings of a whole agent, each a YAML file of the launch package (launch_scripts/config/
// <name>.yaml, read by config_file.h): "default" sets nothing (AgentConfig's own defaults, what the
// learning work picked: quadruped_mpo/doc/learning.md); "paper" is the MPO the paper ran.
#pragma once

#include <string>
#include <vector>

#include "quadruped_mpo/agent/agent_config.h"

namespace quadruped_mpo {

// AgentConfig's defaults with the preset's file applied, validated; throws std::invalid_argument
// naming an unknown preset and the known ones, or the file and key that is wrong.
AgentConfig presetConfig(const std::string& name);

// The presets there are (the files of presetDirectory()), "default" first.
const std::vector<std::string>& presetNames();

}  // namespace quadruped_mpo
