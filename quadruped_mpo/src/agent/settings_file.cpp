#include "quadruped_mpo/agent/settings_file.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cstdlib>
#include <stdexcept>
#include <type_traits>

#include "quadruped_mpo/agent/agent_fields.h"

namespace quadruped_mpo {

namespace {

// One field's value: a list as a flow sequence, a boolean as true/false, a float or double in
// the fewest digits that read back to it exactly (0.333, not 0.333000004), the rest as describe()
// writes it.
template <typename Value>
void emitField(YAML::Emitter& out, const Value& value) {
  if constexpr (std::is_floating_point_v<Value>) {
    char text[64];
    const std::string shortest(text, std::to_chars(text, text + sizeof(text), value).ptr);
    // Kept only if parseField reads it back to the value (strtod, then the field's type).
    out << (static_cast<Value>(std::strtod(shortest.c_str(), nullptr)) == value ? shortest : fieldText(value));
  } else if constexpr (std::is_same_v<Value, std::vector<int>>) {
    out << YAML::Flow << YAML::BeginSeq;
    for (int size : value) out << size;
    out << YAML::EndSeq;
  } else if constexpr (std::is_same_v<Value, bool>) {
    out << (value ? "true" : "false");
  } else {
    out << fieldText(value);
  }
}

}  // namespace

std::string settingsText(const AgentConfig& agent, const RunSettings& run) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  // The agent's fields (those the condition sets come from condition:).
  forEachAgentField(agent, [&out](const FieldInfo& info, const auto& field) {
    if (!info.option) return;
    out << YAML::Key << info.name << YAML::Value;
    emitField(out, field);
  });
  out << YAML::Key << "condition" << YAML::Value << toString(agent.mpo.condition);
  // The driver's own settings.
  out << YAML::Key << kRunSection << YAML::Value << YAML::BeginMap;
  for (const auto& [name, value] : run) out << YAML::Key << name << YAML::Value << value;
  out << YAML::EndMap << YAML::EndMap;
  return "# This run's settings: the agent's (train_move --config FILE takes them) and, under run:, the driver's\n" +
         std::string(out.c_str()) + "\n";
}

RunSettings runSettingsOf(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  if (!root.IsMap()) throw std::invalid_argument(source + " is not a mapping of settings to values");
  const YAML::Node section = root[kRunSection];
  RunSettings run;
  if (!section || section.IsNull()) return run;
  if (!section.IsMap()) throw std::invalid_argument(source + ": " + kRunSection + " is not a mapping of settings to values");
  for (const auto& entry : section) {
    const std::string name = entry.first.as<std::string>();
    if (!entry.second.IsScalar()) {
      throw std::invalid_argument(source + ": " + kRunSection + "." + name + " is not a value");
    }
    run.emplace_back(name, entry.second.as<std::string>());
  }
  return run;
}

}  // namespace quadruped_mpo
