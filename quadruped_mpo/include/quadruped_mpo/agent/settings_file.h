// A run's settings kept once, as data: settings.yaml in its directory, written by the run shell
// (training_run.h) for every driver. At the top level the agent's fields by their names (the
// tables of mpo_fields.h and agent_fields.h) and the condition, as a config file holds them
// (config_file.h): the file is itself a `train_move --config FILE` or `config:=FILE` input that
// gives the same agent config. The mapping run: holds the driver's own settings (the task, the
// budgets, the schedule, the sims, ...), which applyConfigFile passes over.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "quadruped_mpo/agent/agent_config.h"

namespace quadruped_mpo {

// The driver's settings in their order: a name and its value as text (a list comma-separated).
using RunSettings = std::vector<std::pair<std::string, std::string>>;

// The top-level key of the driver's settings.
constexpr const char* kRunSection = "run";

// The file's text: a comment line, every field of the table that a config file may set (floats
// exactly, lists as sequences, booleans true/false), the condition, then run: with run's entries.
std::string settingsText(const AgentConfig& agent, const RunSettings& run);

// The run: mapping of a settings file's text (empty without one). Throws std::invalid_argument
// naming source and the key when the text does not parse, or run: is not a mapping of values.
RunSettings runSettingsOf(const std::string& text, const std::string& source);

}  // namespace quadruped_mpo
