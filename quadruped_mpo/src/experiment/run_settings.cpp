#include "quadruped_mpo/experiment/run_settings.h"

#include <cstdint>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "quadruped_common/atomic_file.h"
#include "quadruped_mpo/agent/config_file.h"
#include "quadruped_mpo/core/mpo_fields.h"
#include "quadruped_mpo/experiment/experiment_arguments.h"

namespace quadruped_mpo {

namespace {

// A budget of run: (an integer >= 0).
std::int64_t budgetOf(const std::string& where, const std::string& text) {
  std::uint64_t value = 0;
  parseField(where, text, &value);
  if (value > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    throw std::invalid_argument(where + " = " + text + " is out of range");
  }
  return static_cast<std::int64_t>(value);
}

}  // namespace

RunSettings experimentRunSettings(const ExperimentConfig& config) {
  return {{"task", quadruped_sim::toString(config.task)},
          {"episode_steps", std::to_string(config.episode_steps)},
          {"action_space", quadruped_sim::toString(config.action_space)}};
}

ExperimentConfig experimentSettings(const std::string& text, const std::string& source) {
  ExperimentConfig config;
  applyConfigText(text, source, &config.agent);
  try {
    config.agent.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  // The driver's entries this experiment has; the others (a node's sims, a bag's topics) are its own.
  for (const auto& [name, value] : runSettingsOf(text, source)) {
    const std::string where = source + ": " + kRunSection + "." + name;
    try {
      if (name == "task") config.task = quadruped_sim::parseTask(value);
      else if (name == "episode_steps") parseField(where, value, &config.episode_steps);
      else if (name == "action_space") config.action_space = quadruped_sim::parseActionSpace(value.c_str());
      else if (name == "environment_step_budget") config.environment_step_budget = budgetOf(where, value);
      else if (name == "gradient_step_budget") config.gradient_step_budget = budgetOf(where, value);
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      throw std::invalid_argument(what.rfind(where, 0) == 0 ? what : where + ": " + what);
    }
  }
  return config;
}

ExperimentConfig readRunSettings(const std::string& run_dir) {
  const std::string settings = run_dir + "/" + RunFiles::kSettings;
  const std::string arguments = run_dir + "/" + RunFiles::kArguments;
  ExperimentConfig config;
  if (std::filesystem::exists(settings)) {
    config = experimentSettings(quadruped_common::readWholeFile(settings), "settings file '" + settings + "'");
  } else if (std::filesystem::exists(arguments)) {
    try {
      config = parseExperimentArguments(readRunArguments(run_dir)).config;
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("'" + arguments + "' is not a train_move command line: " + e.what());
    }
  } else {
    throw std::runtime_error("run directory '" + run_dir + "' holds neither " + RunFiles::kSettings + " nor " +
                             RunFiles::kArguments);
  }
  config.output_dir = run_dir;
  return config;
}

}  // namespace quadruped_mpo
