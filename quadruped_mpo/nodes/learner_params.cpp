#include "learner_params.h"

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "parameter_errors.h"
#include "quadruped_common/node_help.h"
#include "quadruped_mpo/agent/agent_fields.h"
#include "quadruped_mpo/agent/presets.h"
#include "quadruped_mpo/core/product_precision.h"

namespace quadruped_mpo_node {

quadruped_mpo::AgentConfig readAgentConfig(ParamReader* reader, const LearnerNodeConfig& node) {
  // The preset first: the other parameters change its fields (presets.h: default | paper).
  quadruped_mpo::AgentConfig config;
  try {
    config = quadruped_mpo::presetConfig(node.preset);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("parameter ~preset: ") + e.what());
  }
  // Every setting by its name; the condition's switches come from ~condition.
  quadruped_mpo::forEachAgentField(config, [&](const quadruped_mpo::FieldInfo& info, auto& field) {
    if constexpr (!std::is_same_v<std::decay_t<decltype(field)>, quadruped_mpo::ConditionSwitch<quadruped_mpo::Condition>>) {
      if (info.option) reader->read(info.name, &field);
    }
  });
  try {
    config.mpo.condition = quadruped_mpo::parseCondition(node.condition);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("parameter ~condition: ") + e.what());
  }
  try {
    config.schedule = quadruped_mpo::parseLearnerSchedule(node.mode);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("parameter ~mode: ") + e.what());
  }
  // The config's own checks name its fields, which are the parameters' names: said as parameters.
  try {
    config.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(asParameterMessage(e.what()));
  }
  return config;
}

void LearnerNodeConfig::validate() const {
  const auto bad = [](const std::string& name, const std::string& value, const std::string& why) {
    throw std::invalid_argument("parameter ~" + name + " = " + value + " " + why);
  };
  forEachLearnerParam(*this, quadruped_common::ParamChecker());
  if (sim_namespaces.size() > static_cast<std::size_t>(quadruped_mpo::Agent::kMaxActors)) {
    bad("sim_namespaces", std::to_string(sim_namespaces.size()) + " sims",
        "is more than the agent's " + std::to_string(quadruped_mpo::Agent::kMaxActors) + " actors");
  }
  for (std::size_t i = 0; i < sim_namespaces.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (sim_namespaces[i] == sim_namespaces[j]) bad("sim_namespaces", "'" + sim_namespaces[i] + "'", "is listed twice");
    }
  }
  // The library's own parser decides which names exist.
  try {
    quadruped_mpo::parseProductPrecision(matmul_precision);
  } catch (const std::invalid_argument&) {
    bad("matmul_precision", "'" + matmul_precision + "'", "is not one of " + quadruped_mpo::productPrecisionChoices(", "));
  }
  if (!record_topics.empty() && record_bag.empty()) {
    std::string topics;
    for (const std::string& topic : record_topics) topics += (topics.empty() ? "" : ",") + topic;
    bad("record_topics", "'" + topics + "'", "needs ~record_bag (the bag they go to)");
  }
}

std::string scheduleText(bool learning, const quadruped_mpo::AgentConfig& config) {
  if (!learning) return "no gradient steps";
  if (config.schedule == quadruped_mpo::LearnerSchedule::kFreeRunning) return "gradient steps on a learner thread";
  std::ostringstream out;
  out << config.learner_steps_per_env_step << " gradient steps per env step";
  if (config.schedule == quadruped_mpo::LearnerSchedule::kPipelined) out << ", on a worker beside the sim";
  return out.str();
}

std::string learnerUsage() {
  quadruped_common::NodeHelp help(
      "quadruped_mpo", "learner_node",
      "The MPO learner behind the sims' step topics (roslaunch quadruped_launch train.launch): acts on\n"
      "each step, answers with an Action, stores the transitions and runs the gradient steps; the run's\n"
      "files go to ~checkpoint_dir.");
  const LearnerNodeConfig defaults;
  forEachLearnerParam(defaults, help);
  return help
      .note("and the agent's hyper-parameters (agent_fields.h; defaults of the preset default):\n" +
            quadruped_mpo::fieldParameterUsage(quadruped_mpo::AgentConfig()))
      .text();
}

LearnerNodeConfig readNodeConfig(ParamReader* reader) {
  LearnerNodeConfig config;
  forEachLearnerParam(config, *reader);
  config.record_topics.erase(std::remove(config.record_topics.begin(), config.record_topics.end(), std::string()),
                             config.record_topics.end());
  config.validate();
  return config;
}

quadruped_mpo::TrainingRunConfig nodeRunConfig(const LearnerNodeConfig& node, const std::string& sim_names) {
  quadruped_mpo::TrainingRunConfig run;
  run.output_dir = node.checkpoint_dir;
  run.curve_path = node.csv_path;
  run.overwrite = node.overwrite;
  run.start_options = "~resume auto (train.launch resume:=auto) continues it, ~overwrite true (overwrite:=true) replaces it";
  if (node.resume == "auto") {
    run.start = quadruped_mpo::RunStart::kResume;
  } else if (!node.resume.empty()) {
    run.start = quadruped_mpo::RunStart::kFile;
    run.resume_file = node.resume;
  }
  run.environment_step_budget = node.max_environment_steps;
  run.gradient_step_budget = node.max_gradient_steps;
  run.checkpoint_every_steps = node.checkpoint_every_steps;
  run.settings = {{"sim_namespaces", sim_names}, {"learning", node.learning ? "true" : "false"}};
  return run;
}

}  // namespace quadruped_mpo_node
