#include "quadruped_mpo/agent/presets.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "quadruped_mpo/agent/config_file.h"

namespace quadruped_mpo {

const std::vector<std::string>& presetNames() {
  // The preset files, "default" first, the others by name.
  static const std::vector<std::string> names = [] {
    std::vector<std::string> found;
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(presetDirectory(), error)) {
      if (entry.path().extension() == ".yaml") found.push_back(entry.path().stem().string());
    }
    std::sort(found.begin(), found.end(), [](const std::string& a, const std::string& b) {
      return (a == "default") != (b == "default") ? a == "default" : a < b;
    });
    return found;
  }();
  return names;
}

AgentConfig presetConfig(const std::string& name) {
  const std::vector<std::string>& names = presetNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("preset '" + name + "' is unknown: expected one of " + known + " (the .yaml files in " +
                                presetDirectory() + ")");
  }
  AgentConfig config;
  applyConfigFile(presetDirectory() + "/" + name + ".yaml", &config);
  config.validate();
  return config;
}

}  // namespace quadruped_mpo
