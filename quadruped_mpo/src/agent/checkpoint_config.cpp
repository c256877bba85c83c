#include "quadruped_mpo/agent/checkpoint_config.h"

#include <algorithm>
#include <map>
#include <sstream>
#include <stdexcept>

#include "quadruped_mpo/agent/agent_fields.h"

namespace quadruped_mpo {

namespace {

// The fingerprint's "name=value" lines by name; a line without '=' or a name twice is refused.
std::map<std::string, std::string> fingerprintValues(const std::string& fingerprint, const std::string& path) {
  std::map<std::string, std::string> values;
  std::istringstream lines(fingerprint);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos || eq == 0 || !values.emplace(line.substr(0, eq), line.substr(eq + 1)).second) {
      throw std::runtime_error("agent checkpoint '" + path + "' has a config listing that does not parse at '" + line + "'");
    }
  }
  return values;
}

bool isShapeField(const std::string& name) {
  const std::vector<std::string>& shape = checkpointShapeFields();
  return std::find(shape.begin(), shape.end(), name) != shape.end();
}

}  // namespace

const std::vector<std::string>& checkpointShapeFields() {
  static const std::vector<std::string> fields{"observation_dim", "action_dim",   "policy_layers", "critic_layers",
                                               "replay_size",     "augmentation", "mirror_loss",   "equivariant",
                                               "critic_layer_norm", "observation_normalization", "critic_atoms",
                                               "critic_value_min", "critic_value_max"};
  return fields;
}

AgentConfig checkpointConfig(const std::string& path, const AgentConfig& requested, std::vector<std::string>* taken) {
  const std::string fingerprint = readAgentCheckpointFingerprint(path);
  const std::map<std::string, std::string> saved = fingerprintValues(fingerprint, path);
  auto fail = [&path](const std::string& what) { throw std::runtime_error("agent checkpoint '" + path + "': " + what); };
  AgentConfig config = requested;
  const AgentConfig defaults;
  std::vector<std::string> changes;

  // The value the file gives a field: its line, or the default where the listing leaves a field
  // out at its default. Shape fields must equal the request's; the others are taken.
  // A saved value parsed into a field; a bad one is the file's fault, named as such.
  auto parseSaved = [&](const char* name, const std::string& text, auto* field) {
    try {
      parseField(name, text, field);
    } catch (const std::invalid_argument& e) {
      fail(std::string("its config listing has a bad value: ") + e.what());
    }
  };
  auto take = [&](const FieldInfo& info, const std::string& default_text, auto* field) {
    const auto line = saved.find(info.name);
    if (line == saved.end() && info.listed_at_default) fail("its config listing has no " + std::string(info.name));
    const std::string value = line != saved.end() ? line->second : default_text;
    const std::string asked = fieldText(*field);
    if (value == asked) return;
    if (isShapeField(info.name)) {
      fail(std::string(info.name) + ": the checkpoint has " + value + ", this run " + asked +
           " (it shapes the networks, the replay or the condition)");
    }
    parseSaved(info.name, value, field);
    changes.push_back(std::string(info.name) + "=" + value + " (asked: " + asked + ")");
  };
  std::vector<std::string> default_texts;
  forEachMpoField(defaults.mpo, [&](const FieldInfo&, const auto& field) { default_texts.push_back(fieldText(field)); });
  std::size_t i = 0;
  forEachMpoField(config.mpo, [&](const FieldInfo& info, auto& field) { take(info, default_texts[i++], &field); });

  // The agent's own: the evaluation schedule, the exploration noise (listed when not white), the
  // action repeat (listed when not 1) and the update ratio.
  take(FieldInfo{"evaluation_interval", nullptr, ""}, fieldText(defaults.evaluation_interval), &config.evaluation_interval);
  take(FieldInfo{"evaluation_episodes", nullptr, ""}, fieldText(defaults.evaluation_episodes), &config.evaluation_episodes);
  // A field listed only when it is not at its default: its line, or the default without one.
  auto takeListedWhenSet = [&](const char* name, auto default_value, auto* field) {
    const auto line = saved.find(name);
    const auto asked = *field;
    auto value = default_value;
    if (line != saved.end()) parseSaved(name, line->second, &value);
    if (value == asked) return;
    changes.push_back(std::string(name) + "=" + fieldText(value) + " (asked: " + fieldText(asked) + ")");
    *field = value;
  };
  takeListedWhenSet("exploration_correlation", defaults.exploration_correlation, &config.exploration_correlation);
  takeListedWhenSet("action_repeat", defaults.action_repeat, &config.action_repeat);
  {
    const auto line = saved.find("learner_steps_per_env_step");
    if (line == saved.end()) fail("its config listing has no learner_steps_per_env_step");
    double ratio = 0;
    parseSaved("learner_steps_per_env_step", line->second, &ratio);
    const double asked = requested.learner_steps_per_env_step;
    config.learner_steps_per_env_step = ratio;
    if (ratio != asked) {
      changes.push_back("learner_steps_per_env_step=" + line->second + " (asked: " + fieldText(asked) + ")");
    }
  }

  // The rebuilt config must be the one the file was made with, line for line.
  const std::string rebuilt = agentCheckpointFingerprint(config);
  if (rebuilt != fingerprint) fail("its config listing does not rebuild into a config (it lists fields this build does not know?)");
  if (taken != nullptr) *taken = std::move(changes);
  return config;
}

AgentConfig checkpointConfig(const std::string& path) {
  // The shapes from the file first, so that nothing is checked against a request.
  const std::map<std::string, std::string> saved = fingerprintValues(readAgentCheckpointFingerprint(path), path);
  AgentConfig shapes;
  forEachMpoField(shapes.mpo, [&](const FieldInfo& info, auto& field) {
    const auto line = saved.find(info.name);
    if (!isShapeField(info.name) || line == saved.end()) return;
    try {
      parseField(info.name, line->second, &field);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error("agent checkpoint '" + path + "': its config listing has a bad value: " + e.what());
    }
  });
  return checkpointConfig(path, shapes);
}

}  // namespace quadruped_mpo
