#include "quadruped_mpo/mpo_config.h"

#include "quadruped_mpo/mpo_fields.h"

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

void requirePositive(const char* field, double value) {
  if (!(std::isfinite(value) && value > 0)) reject(field, value, "must be finite and > 0");
}

void requireFinite(const char* field, double value) {
  if (!std::isfinite(value)) reject(field, value, "must be finite");
}

void requireLayers(const char* field, const std::vector<int>& layers) {
  if (layers.empty()) reject(field, "[]", "needs at least one hidden layer");
  for (int size : layers) {
    if (size <= 0) reject(field, size, "every layer size must be > 0");
  }
}

void requireUnitOpen(const char* field, double value) {
  if (!(value >= 0 && value < 1)) reject(field, value, "must be in [0, 1)");
}

}  // namespace

void MpoConfig::validate() const {
  if (observation_dim <= 0) reject("observation_dim", observation_dim, "must be > 0");
  if (action_dim <= 0) reject("action_dim", action_dim, "must be > 0");
  requireLayers("policy_layers", policy_layers);
  requireLayers("critic_layers", critic_layers);
  requirePositive("init_scale", init_scale);
  requirePositive("output_init_scale", output_init_scale);
  requirePositive("init_stddev", init_stddev);
  if (!(min_stddev >= 0 && std::isfinite(min_stddev))) reject("min_stddev", min_stddev, "must be >= 0");
  if (num_samples < 1) reject("num_samples", num_samples, "must be >= 1");
  requirePositive("epsilon", epsilon);
  requirePositive("epsilon_mean", epsilon_mean);
  requirePositive("epsilon_stddev", epsilon_stddev);
  requirePositive("epsilon_penalty", epsilon_penalty);
  requireFinite("init_log_temperature", init_log_temperature);
  requireFinite("init_log_alpha_mean", init_log_alpha_mean);
  requireFinite("init_log_alpha_stddev", init_log_alpha_stddev);
  requireFinite("dual_floor", dual_floor);
  requirePositive("policy_learning_rate", policy_learning_rate);
  requirePositive("critic_learning_rate", critic_learning_rate);
  requirePositive("dual_learning_rate", dual_learning_rate);
  requireUnitOpen("adam_beta1", adam_beta1);
  requireUnitOpen("adam_beta2", adam_beta2);
  requirePositive("adam_epsilon", adam_epsilon);
  requirePositive("max_gradient_norm", max_gradient_norm);
  if (target_update_period < 1) reject("target_update_period", target_update_period, "must be >= 1");
  if (batch_size < 1) reject("batch_size", batch_size, "must be >= 1");
  if (!(discount >= 0 && discount <= 1)) reject("discount", discount, "must be in [0, 1]");
  if (n_step < 1) reject("n_step", n_step, "must be >= 1");
  if (replay_size < 1) reject("replay_size", replay_size, "must be >= 1");
  if (min_replay_size < 1 || min_replay_size > replay_size) {
    reject("min_replay_size", min_replay_size, "must be in [1, replay_size]");
  }
  requirePositive("samples_per_insert", samples_per_insert);
  if (!(std::isfinite(mirror_loss_weight) && mirror_loss_weight >= 0)) {
    reject("mirror_loss_weight", mirror_loss_weight, "must be finite and >= 0");
  }
  // One condition at a time: the combinations are not conditions of the study, and some are
  // redundant (mirrored data changes nothing for an invariant critic but its cost).
  if (static_cast<int>(augmentation) + static_cast<int>(mirror_loss) + static_cast<int>(equivariant) > 1) {
    reject("augmentation, mirror_loss, equivariant",
           std::to_string(augmentation) + ", " + std::to_string(mirror_loss) + ", " + std::to_string(equivariant),
           "at most one of them may be on (one condition)");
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
