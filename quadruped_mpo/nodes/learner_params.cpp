#include "learner_params.h"

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "quadruped_mpo/agent_fields.h"
#include "quadruped_mpo/presets.h"

namespace quadruped_mpo_node {

namespace {

const char* typeName(XmlRpc::XmlRpcValue::Type type) {
  switch (type) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return "a bool";
    case XmlRpc::XmlRpcValue::TypeInt: return "an integer";
    case XmlRpc::XmlRpcValue::TypeDouble: return "a float";
    case XmlRpc::XmlRpcValue::TypeString: return "a string";
    case XmlRpc::XmlRpcValue::TypeArray: return "a list";
    case XmlRpc::XmlRpcValue::TypeStruct: return "a dictionary";
    default: return "another type";
  }
}

// A number as an integer or a float parameter holds it (floats accept integers), or as a string
// that is wholly a number: roslaunch types value="3e-4" as a string (no '.' in it).
bool asDouble(XmlRpc::XmlRpcValue& value, double* out) {
  if (value.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
    *out = static_cast<double>(value);
    return true;
  }
  if (value.getType() == XmlRpc::XmlRpcValue::TypeInt) {
    *out = static_cast<int>(value);
    return true;
  }
  if (value.getType() == XmlRpc::XmlRpcValue::TypeString) {
    const std::string text = static_cast<std::string>(value);
    char* end = nullptr;
    const double number = std::strtod(text.c_str(), &end);
    if (!text.empty() && end == text.c_str() + text.size()) {
      *out = number;
      return true;
    }
  }
  return false;
}

// Shortest text that reads back as the same value (logs must show what the learner uses).
template <typename T>
std::string exact(T value) {
  std::ostringstream out;
  out << std::setprecision(std::numeric_limits<T>::max_digits10) << value;
  return out.str();
}

template <typename T>
std::string listText(const std::vector<T>& values) {
  std::ostringstream out;
  out << '[';
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? ", " : "") << values[i];
  out << ']';
  return out.str();
}

}  // namespace

bool ParamReader::fetch(const std::string& name, XmlRpc::XmlRpcValue* value) {
  known_.insert(name);
  return pnh_.getParam(name, *value);
}

void ParamReader::wrongType(const std::string& name, XmlRpc::XmlRpcValue& value, const char* expected) const {
  std::string text;
  try {
    text = value.toXml();
  } catch (const std::exception&) {
    text = "?";
  }
  throw std::invalid_argument("parameter " + pnh_.resolveName(name) + " holds " + typeName(value.getType()) + " (" +
                              text + "), expected " + expected);
}

void ParamReader::log(const std::string& name, const std::string& text) const {
  ROS_INFO("%s: param ~%s = %s", node_.c_str(), name.c_str(), text.c_str());
}

void ParamReader::read(const std::string& name, int* value) {
  XmlRpc::XmlRpcValue v;
  if (fetch(name, &v)) {
    if (v.getType() != XmlRpc::XmlRpcValue::TypeInt) wrongType(name, v, "an integer");
    *value = static_cast<int>(v);
  }
  log(name, std::to_string(*value));
}

void ParamReader::read(const std::string& name, double* value) {
  XmlRpc::XmlRpcValue v;
  if (fetch(name, &v) && !asDouble(v, value)) wrongType(name, v, "a number");
  log(name, exact(*value));
}

void ParamReader::read(const std::string& name, float* value) {
  XmlRpc::XmlRpcValue v;
  double number = 0;
  if (fetch(name, &v)) {
    if (!asDouble(v, &number)) wrongType(name, v, "a number");
    *value = static_cast<float>(number);
  }
  log(name, exact(*value));
}

void ParamReader::read(const std::string& name, bool* value) {
  XmlRpc::XmlRpcValue v;
  if (fetch(name, &v)) {
    if (v.getType() != XmlRpc::XmlRpcValue::TypeBoolean) wrongType(name, v, "true or false");
    *value = static_cast<bool>(v);
  }
  log(name, *value ? "true" : "false");
}

void ParamReader::read(const std::string& name, std::uint64_t* value) {
  XmlRpc::XmlRpcValue v;
  if (fetch(name, &v)) {
    // XmlRpc integers are 32-bit: larger seeds come as strings of digits.
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt && static_cast<int>(v) >= 0) {
      *value = static_cast<std::uint64_t>(static_cast<int>(v));
    } else if (v.getType() == XmlRpc::XmlRpcValue::TypeString &&
               static_cast<std::string>(v).find_first_not_of("0123456789") == std::string::npos &&
               !static_cast<std::string>(v).empty()) {
      *value = std::stoull(static_cast<std::string>(v));
    } else {
      wrongType(name, v, "a non-negative integer");
    }
  }
  log(name, std::to_string(*value));
}

void ParamReader::read(const std::string& name, std::string* value) {
  XmlRpc::XmlRpcValue v;
  if (fetch(name, &v)) {
    if (v.getType() != XmlRpc::XmlRpcValue::TypeString) wrongType(name, v, "a string");
    *value = static_cast<std::string>(v);
  }
  log(name, "'" + *value + "'");
}

void ParamReader::read(const std::string& name, std::vector<int>* value) {
  XmlRpc::XmlRpcValue v;
  if (fetch(name, &v)) {
    std::vector<int> list;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) {
      list.push_back(static_cast<int>(v));  // one layer: "64" arrives as an integer
    } else if (v.getType() == XmlRpc::XmlRpcValue::TypeArray) {
      for (int i = 0; i < v.size(); ++i) {
        if (v[i].getType() != XmlRpc::XmlRpcValue::TypeInt) wrongType(name, v, "a list of integers");
        list.push_back(static_cast<int>(v[i]));
      }
    } else if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
      // "64,64" from a launch argument.
      std::stringstream parts(static_cast<std::string>(v));
      for (std::string part; std::getline(parts, part, ',');) {
        std::size_t used = 0;
        int entry = 0;
        try {
          entry = std::stoi(part, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || part.find_first_not_of(" ", used) != std::string::npos) wrongType(name, v, "a list of integers");
        list.push_back(entry);
      }
    } else {
      wrongType(name, v, "a list of integers");
    }
    *value = list;
  }
  log(name, listText(*value));
}

void ParamReader::read(const std::string& name, std::vector<std::string>* value) {
  XmlRpc::XmlRpcValue v;
  if (fetch(name, &v)) {
    std::vector<std::string> list;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeArray) {
      for (int i = 0; i < v.size(); ++i) {
        if (v[i].getType() != XmlRpc::XmlRpcValue::TypeString) wrongType(name, v, "a list of strings");
        list.push_back(static_cast<std::string>(v[i]));
      }
    } else if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
      // "sim0,sim1" from a launch argument; "" is one entry: the node's own namespace.
      std::stringstream parts(static_cast<std::string>(v));
      std::string part;
      while (std::getline(parts, part, ',')) list.push_back(part);
      if (list.empty()) list.push_back("");
    } else {
      wrongType(name, v, "a list of strings");
    }
    *value = list;
  }
  std::vector<std::string> quoted;
  for (const std::string& entry : *value) quoted.push_back("'" + entry + "'");
  log(name, listText(quoted));
}

std::vector<std::string> ParamReader::unknown() const {
  std::vector<std::string> names, result;
  if (!ros::param::getParamNames(names)) return result;
  const std::string prefix = pnh_.getNamespace() + "/";
  for (const std::string& full : names) {
    if (full.rfind(prefix, 0) != 0) continue;
    // The first path element below the node's namespace (a dictionary parameter's members belong to it).
    const std::string rest = full.substr(prefix.size());
    const std::string name = rest.substr(0, rest.find('/'));
    if (!known_.count(name) && (result.empty() || result.back() != name)) result.push_back(name);
  }
  return result;
}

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
  quadruped_mpo::forEachAgentField(config, [&](const quadruped_mpo::FieldInfo& info, auto& field) {
    reader->read(info.name, &field);
  });
  std::string condition = "normal";
  std::string mode = "lockstep";
  reader->read("condition", &condition);
  reader->read("mode", &mode);
  try {
    config.mpo.augmentation = quadruped_mpo::parseCondition(condition) == quadruped_mpo::Condition::kAugmented;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("parameter ~condition: ") + e.what());
  }
  try {
    config.schedule = quadruped_mpo::parseLearnerSchedule(mode);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("parameter ~mode: ") + e.what());
  }
  // The config's own checks name its fields, which are the parameters' names.
  config.validate();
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
  if (!(std::isfinite(shutdown_grace) && shutdown_grace >= 0)) {
    bad("shutdown_grace", std::to_string(shutdown_grace), "is not a time >= 0");
  }
  if (wait_for_subscribers < 0) bad("wait_for_subscribers", std::to_string(wait_for_subscribers), "is negative");
  if (action_subscribers < 1) bad("action_subscribers", std::to_string(action_subscribers), "is below 1 (the sim itself)");
  if (!(std::isfinite(answer_timeout) && answer_timeout >= 0)) {
    bad("answer_timeout", std::to_string(answer_timeout), "is not a time >= 0");
  }
}

LearnerNodeConfig readNodeConfig(ParamReader* reader) {
  LearnerNodeConfig config;
  reader->read("sim_namespaces", &config.sim_namespaces);
  reader->read("mirror_map_topic", &config.mirror_map_topic);
  reader->read("use_mirror", &config.use_mirror);
  reader->read("checkpoint_dir", &config.checkpoint_dir);
  reader->read("csv_path", &config.csv_path);
  reader->read("resume", &config.resume);
  reader->read("checkpoint_every_steps", &config.checkpoint_every_steps);
  reader->read("max_environment_steps", &config.max_environment_steps);
  reader->read("max_gradient_steps", &config.max_gradient_steps);
  reader->read("learning", &config.learning);
  reader->read("statistics_period", &config.statistics_period);
  reader->read("threads", &config.threads);
  reader->read("wait_for_subscribers", &config.wait_for_subscribers);
  reader->read("action_subscribers", &config.action_subscribers);
  reader->read("answer_timeout", &config.answer_timeout);
  reader->read("shutdown_grace", &config.shutdown_grace);
  config.validate();
  return config;
}

quadruped_mpo::TrainingRunConfig nodeRunConfig(const LearnerNodeConfig& node, const quadruped_mpo::AgentConfig& agent,
                                               const std::string& sim_names) {
  quadruped_mpo::TrainingRunConfig run;
  run.output_dir = node.checkpoint_dir;
  run.curve_path = node.csv_path;
  if (node.resume == "auto") {
    run.start = quadruped_mpo::RunStart::kResume;
  } else if (!node.resume.empty()) {
    run.start = quadruped_mpo::RunStart::kFile;
    run.resume_file = node.resume;
  }
  run.environment_step_budget = node.max_environment_steps;
  run.gradient_step_budget = node.max_gradient_steps;
  run.checkpoint_every_steps = node.checkpoint_every_steps;
  const char* condition = agent.mpo.augmentation ? "augmented" : "normal";
  std::ostringstream description;
  description << "condition=" << condition << "\nsim_namespaces=" << sim_names
              << "\nlearning=" << (node.learning ? "true" : "false")
              << "\nmax_environment_steps=" << node.max_environment_steps
              << "\nmax_gradient_steps=" << node.max_gradient_steps << '\n';
  run.description = description.str();
  // train_move's options for the same agent (its default preset, then what differs), so that the
  // tools reading a run (gait_symmetry) rebuild this config. A run without a budget is saved with
  // the largest one.
  const std::int64_t budget = node.max_environment_steps > 0 ? node.max_environment_steps
                                                             : std::numeric_limits<std::int64_t>::max();
  run.arguments = {"--output-dir", node.checkpoint_dir, "--condition", condition, "--env-steps", std::to_string(budget)};
  if (node.max_gradient_steps > 0) run.arguments.insert(run.arguments.end(), {"--gradient-steps", std::to_string(node.max_gradient_steps)});
  const std::vector<std::string> fields = quadruped_mpo::fieldArguments(agent, quadruped_mpo::AgentConfig());
  run.arguments.insert(run.arguments.end(), fields.begin(), fields.end());
  return run;
}

}  // namespace quadruped_mpo_node
