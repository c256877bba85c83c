#include "quadruped_mpo/agent/config_file.h"

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "quadruped_mpo/agent/agent_fields.h"
#include "quadruped_mpo/agent/settings_file.h"

namespace quadruped_mpo {

namespace {

// A YAML value as the field parser reads it: a sequence joined by commas, true/false as 1/0.
std::string fieldTextOf(const YAML::Node& node, const std::string& where) {
  if (node.IsSequence()) {
    std::string text;
    for (const YAML::Node& item : node) {
      if (!item.IsScalar()) throw std::invalid_argument(where + " holds a list of lists");
      text += (text.empty() ? "" : ",") + item.as<std::string>();
    }
    return text;
  }
  if (!node.IsScalar()) throw std::invalid_argument(where + " is not a value or a list");
  const std::string text = node.as<std::string>();
  if (text == "true" || text == "True") return "1";
  if (text == "false" || text == "False") return "0";
  return text;
}

// Sets config's fields from the settings of root (the whole file, or its section), named source
// in errors. A settings file's run: (settings_file.h) is the driver's and passed over; the
// condition is taken by its name.
void applySettings(const YAML::Node& root, const std::string& source, bool top_level, AgentConfig* config) {
  if (root.IsNull()) return;  // an empty file sets nothing
  if (!root.IsMap()) throw std::invalid_argument(source + " is not a mapping of settings to values");
  AgentConfig changed = *config;
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    const std::string where = source + ": " + key;
    if (top_level && key == kRunSection) continue;
    if (key == "condition") {
      try {
        changed.mpo.condition = parseCondition(fieldTextOf(entry.second, where));
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(where + ": " + e.what());
      }
      continue;
    }
    bool known = false;
    forEachAgentField(changed, [&](const FieldInfo& info, auto& field) {
      if (key != info.name) return;
      known = true;
      if (!info.option) {
        throw std::invalid_argument(where + (info.instead != nullptr ? std::string(" is not a setting: give ") + info.instead
                                                                     : std::string(" is set by the condition, not on its own")));
      }
      parseField(where, fieldTextOf(entry.second, where), &field);
    });
    if (!known) throw std::invalid_argument(where + " is not a setting (train_move --help lists them)");
  }
  *config = changed;
}

}  // namespace

void applyConfigFile(const std::string& path, AgentConfig* config, const std::string& section) {
  const std::string source = "config file '" + path + "'";
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  if (!section.empty()) {
    if (!root.IsMap()) throw std::invalid_argument(source + " is not a mapping of sections");
    root = root[section];
  }
  applySettings(root, source, section.empty(), config);
}

void applyConfigText(const std::string& text, const std::string& source, AgentConfig* config) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  applySettings(root, source, true, config);
}

std::string presetDirectory() {
  const char* env = std::getenv("QUADRUPED_PRESET_DIR");
  if (env != nullptr && env[0] != '\0') return env;
  if (std::filesystem::is_directory(QUADRUPED_PRESET_INSTALL_DIR)) return QUADRUPED_PRESET_INSTALL_DIR;
  return QUADRUPED_PRESET_SOURCE_DIR;
}

}  // namespace quadruped_mpo
