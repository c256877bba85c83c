// A training run's settings as the Move experiment reads and writes them: the entries of
// settings.yaml's run: mapping that train_move's runs carry (the task, the episode length, the
// action space), and an ExperimentConfig read back from a settings file, from a run directory
// (loadRun, the tools reading a run) or from a learner bag's settings (train_from_bag).
#pragma once

#include <string>

#include "quadruped_mpo/agent/settings_file.h"
#include "quadruped_mpo/experiment/experiment.h"

namespace quadruped_mpo {

// The run: entries of a train_move run: task, episode_steps, action_space.
RunSettings experimentRunSettings(const ExperimentConfig& config);

// The config of a settings text: the agent's fields and condition (applyConfigText, on the preset
// default) and, from run:, the task, episode_steps, action_space and the budgets where present
// (a learner node's run has no task: the sim's). Validated agent config. Throws
// std::invalid_argument naming source and the key of a value that does not parse or fails its check.
ExperimentConfig experimentSettings(const std::string& text, const std::string& source);

// The settings of the run in run_dir: its settings.yaml, or (a directory without one) the
// train_move command line of its arguments.txt (RunFiles::kArguments). output_dir is run_dir.
// Throws std::invalid_argument naming the file and the key (or argument) that is malformed, and
// std::runtime_error naming the file when neither exists.
ExperimentConfig readRunSettings(const std::string& run_dir);

}  // namespace quadruped_mpo
