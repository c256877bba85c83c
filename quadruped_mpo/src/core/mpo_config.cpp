#include "quadruped_mpo/core/mpo_config.h"

#include "quadruped_mpo/core/mpo_fields.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace quadruped_mpo {

namespace {

// The one way to fail: the field's name and the value it had.
template <typename T>
[[noreturn]] void reject(const char* field, const T& value, const char* requirement) {
  std::ostringstream message;
  message << "MpoConfig." << field << " = " << value << " is invalid: " << requirement;
  throw std::invalid_argument(message.str());
}

// The value a rejection shows: a number as it is, a list by its first bad size ("[]" when empty).
template <typename T>
std::string shown(const T& value) {
  std::ostringstream out;
  out << value;
  return out.str();
}
std::string shown(const ConditionSwitch<const Condition>& value) { return fieldText(value); }
std::string shown(const std::vector<int>& layers) {
  if (layers.empty()) return "[]";
  for (int size : layers) {
    if (size <= 0) return std::to_string(size);
  }
  return fieldText(layers);
}

}  // namespace

Condition parseCondition(const std::string& name) {
  for (Condition c : {Condition::kNormal, Condition::kAugmented, Condition::kMirrorLoss, Condition::kEquivariant}) {
    if (name == toString(c)) return c;
  }
  throw std::invalid_argument("condition '" + name +
                              "' is unknown: expected normal, augmented, mirror_loss or equivariant");
}

const char* toString(Condition condition) {
  switch (condition) {
    case Condition::kAugmented:
      return "augmented";
    case Condition::kMirrorLoss:
      return "mirror_loss";
    case Condition::kEquivariant:
      return "equivariant";
    case Condition::kNormal:
      break;
  }
  return "normal";
}

void MpoConfig::validate() const {
  // Each field on its own, by the check the table declares for it.
  forEachMpoField(*this, [](const FieldInfo& info, const auto& value) {
    const std::string why = fieldCheckFailure(info.check, value);
    if (!why.empty()) reject(info.name, shown(value), why.c_str());
  });
  // Across fields.
  if (min_replay_size < 1 || min_replay_size > replay_size) {
    reject("min_replay_size", min_replay_size, "must be in [1, replay_size]");
  }
  const std::size_t fewest_layers = std::min(policy_layers.size(), critic_layers.size()) + 1;
  if (static_cast<std::size_t>(reset_layers) > fewest_layers) {
    reject("reset_layers", reset_layers, "must be at most the linear layers of the policy and of the critic");
  }
  if (!(critic_value_max > critic_value_min)) {
    reject("critic_value_max", critic_value_max, "must be > critic_value_min");
  }
}

float MpoConfig::epsilonMeanPerDimension() const {
  return divide_epsilon_mean_by_action_dim ? epsilon_mean / static_cast<float>(action_dim) : epsilon_mean;
}

std::string describe(const MpoConfig& c) {
  // One "name=value" line per field, in the table's order (checkpoint fingerprints compare it). A
  // field added after checkpoints were written is listed only away from its default, so that their
  // fingerprints still match a config that leaves it there.
  static const std::vector<std::string> defaults = [] {
    std::vector<std::string> texts;
    const MpoConfig defaults_config;
    forEachMpoField(defaults_config, [&texts](const FieldInfo&, const auto& field) { texts.push_back(fieldText(field)); });
    return texts;
  }();
  std::string text;
  std::size_t i = 0;
  forEachMpoField(c, [&](const FieldInfo& info, const auto& field) {
    const std::string value = fieldText(field);
    if (info.listed_at_default || value != defaults[i]) text += std::string(info.name) + "=" + value + "\n";
    ++i;
  });
  return text;
}

}  // namespace quadruped_mpo
