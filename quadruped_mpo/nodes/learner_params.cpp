#include "learner_params.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "parameter_errors.h"
#include "quadruped_mpo/agent/agent_fields.h"
#include "quadruped_mpo/agent/presets.h"
#include "quadruped_mpo/core/product_precision.h"

namespace quadruped_mpo_node {

quadruped_mpo::AgentConfig readAgentConfig(ParamReader* reader) {
  // ~preset first: the other parameters change its fields (presets.h: default | paper).
  std::string preset = "default";
  reader->read("preset", &preset);
  quadruped_mpo::AgentConfig config;
  try {
    config = quadruped_mpo::presetConfig(preset);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("parameter ~preset: ") + e.what());
  }
  // Every field by its name; the condition's switches come from ~condition below.
  quadruped_mpo::forEachAgentField(config, [&](const quadruped_mpo::FieldInfo& info, auto& field) {
    if constexpr (!std::is_same_v<std::decay_t<decltype(field)>, quadruped_mpo::ConditionSwitch<quadruped_mpo::Condition>>) {
      reader->read(info.name, &field);
    }
  });
  std::string condition = "normal";
  std::string mode = "lockstep";
  reader->read("condition", &condition);
  reader->read("mode", &mode);
  try {
    config.mpo.condition = quadruped_mpo::parseCondition(condition);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("parameter ~condition: ") + e.what());
  }
  try {
    config.schedule = quadruped_mpo::parseLearnerSchedule(mode);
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
  if (sim_namespaces.empty()) bad("sim_namespaces", "[]", "is empty: name at least one sim ('' is this namespace)");
  if (sim_namespaces.size() > static_cast<std::size_t>(quadruped_mpo::Agent::kMaxActors)) {
    bad("sim_namespaces", std::to_string(sim_namespaces.size()) + " sims",
        "is more than the agent's " + std::to_string(quadruped_mpo::Agent::kMaxActors) + " actors");
  }
  for (std::size_t i = 0; i < sim_namespaces.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (sim_namespaces[i] == sim_namespaces[j]) bad("sim_namespaces", "'" + sim_namespaces[i] + "'", "is listed twice");
    }
  }
  if (mirror_map_topic.empty()) bad("mirror_map_topic", "''", "is empty");
  if (checkpoint_dir.empty()) bad("checkpoint_dir", "''", "is empty");
  if (checkpoint_every_steps < 0) bad("checkpoint_every_steps", std::to_string(checkpoint_every_steps), "is negative");
  if (max_environment_steps < 0) bad("max_environment_steps", std::to_string(max_environment_steps), "is negative");
  if (max_gradient_steps < 0) bad("max_gradient_steps", std::to_string(max_gradient_steps), "is negative");
  if (!(std::isfinite(statistics_period) && statistics_period >= 0)) {
    bad("statistics_period", std::to_string(statistics_period), "is not a period >= 0");
  }
  if (threads < 1) bad("threads", std::to_string(threads), "is below 1");
  // The library's own parser decides which names exist.
  try {
    quadruped_mpo::parseProductPrecision(matmul_precision);
  } catch (const std::invalid_argument&) {
    bad("matmul_precision", "'" + matmul_precision + "'", "is not float32 or bfloat16");
  }
  if (!(std::isfinite(shutdown_grace) && shutdown_grace >= 0)) {
    bad("shutdown_grace", std::to_string(shutdown_grace), "is not a time >= 0");
  }
  if (wait_for_subscribers < 0) bad("wait_for_subscribers", std::to_string(wait_for_subscribers), "is negative");
  if (action_subscribers < 1) bad("action_subscribers", std::to_string(action_subscribers), "is below 1 (the sim itself)");
  if (!(std::isfinite(answer_timeout) && answer_timeout >= 0)) {
    bad("answer_timeout", std::to_string(answer_timeout), "is not a time >= 0");
  }
  if (!record_topics.empty() && record_bag.empty()) {
    std::string topics;
    for (const std::string& topic : record_topics) topics += (topics.empty() ? "" : ",") + topic;
    bad("record_topics", "'" + topics + "'", "needs ~record_bag (the bag they go to)");
  }
}

constexpr const char* kUsage =
    "usage: rosrun quadruped_mpo learner_node [_name:=value ...] (roslaunch quadruped_launch train.launch)\n"
    "  the MPO learner behind the sims' step topics; its private parameters:\n"
    "  ~preset default|paper, ~condition normal|augmented|mirror_loss|equivariant,\n"
    "  ~mode lockstep|free, ~sim_namespaces '',\n"
    "  ~mirror_map_topic mirror_map, ~use_mirror true, ~checkpoint_dir learner, ~csv_path '',\n"
    "  ~resume ''|auto|FILE, ~overwrite false, ~checkpoint_every_steps 20000, ~max_environment_steps 0,\n"
    "  ~max_gradient_steps 0, ~learning true, ~statistics_period 1.0, ~threads 1, ~matmul_precision float32,\n"
    "  ~wait_for_subscribers 0, ~action_subscribers 1, ~answer_timeout 10.0, ~shutdown_grace 5.0, ~record_bag '',\n"
    "  ~record_topics ''\n"
    "  (learner_params.h says what each does)\n"
    "  and the agent's hyper-parameters (agent_fields.h; defaults of the preset default):\n";

std::string scheduleText(bool learning, const quadruped_mpo::AgentConfig& config) {
  if (!learning) return "no gradient steps";
  if (config.schedule == quadruped_mpo::LearnerSchedule::kFreeRunning) return "gradient steps on a learner thread";
  std::ostringstream out;
  out << config.learnerStepsPerEnvironmentStep() << " gradient steps per env step";
  return out.str();
}

std::string learnerUsage() { return kUsage + quadruped_mpo::fieldParameterUsage(quadruped_mpo::AgentConfig()); }

LearnerNodeConfig readNodeConfig(ParamReader* reader) {
  LearnerNodeConfig config;
  reader->read("sim_namespaces", &config.sim_namespaces);
  reader->read("mirror_map_topic", &config.mirror_map_topic);
  reader->read("use_mirror", &config.use_mirror);
  reader->read("checkpoint_dir", &config.checkpoint_dir);
  reader->read("csv_path", &config.csv_path);
  reader->read("resume", &config.resume);
  reader->read("overwrite", &config.overwrite);
  reader->read("checkpoint_every_steps", &config.checkpoint_every_steps);
  reader->read("max_environment_steps", &config.max_environment_steps);
  reader->read("max_gradient_steps", &config.max_gradient_steps);
  reader->read("learning", &config.learning);
  reader->read("statistics_period", &config.statistics_period);
  reader->read("threads", &config.threads);
  reader->read("matmul_precision", &config.matmul_precision);
  reader->read("wait_for_subscribers", &config.wait_for_subscribers);
  reader->read("action_subscribers", &config.action_subscribers);
  reader->read("answer_timeout", &config.answer_timeout);
  reader->read("shutdown_grace", &config.shutdown_grace);
  reader->read("record_bag", &config.record_bag);
  reader->read("record_topics", &config.record_topics);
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
