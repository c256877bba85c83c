// Every hyper-parameter of the MPO learner declared once (the agent's own fields follow in
// agent_fields.h): its name (describe()'s line, the ROS parameter, the YAML key, and train_move's
// flag, flagOf()), an older spelling of the flag where there was one, and its help line. The default is the field's initialiser in MpoConfig; describe(), the
// command line (its parser and its usage text), the learner node's parameters, the config files
// and a run's settings.yaml all walk this table, so a field added here reaches every one of them. Each field's
// own check is declared here too; MpoConfig::validate applies them, then checks fields against
// each other (min_replay_size against replay_size).
#pragma once

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "quadruped_mpo/core/mpo_config.h"

namespace quadruped_mpo {

// What a field's value must be on its own (checks across fields stay in the validate()s).
enum class FieldCheck {
  kAny,          // any value of its type
  kPositive,     // finite and > 0 (an integer: >= 1)
  kNonNegative,  // finite and >= 0
  kFinite,       // finite
  kUnitOpen,     // in [0, 1)
  kUnitClosed,   // in [0, 1]
  kLayers,       // at least one layer, every size > 0
};

struct FieldInfo {
  const char* name;   // as in the struct: the ROS parameter ~name, the YAML key, describe()'s line
  const char* alias;  // an older spelling of the flag, still accepted with a warning; nullptr: none
  const char* help;   // one line
  FieldCheck check = FieldCheck::kAny;
  // describe() lists the field at its default too. False for fields added after checkpoints were
  // written: they are listed only when set, so those checkpoints' fingerprints still match.
  bool listed_at_default = true;
  // train_move takes it as flagOf(info); false: set through another option (the condition), or
  // not a setting at all.
  bool option = true;
  // A field that is not an option: what to set instead (nullptr: the condition sets it).
  const char* instead = nullptr;
};

// A field's train_move flag: "--" and its name with '-' for '_' ("--target-update-period").
std::string flagOf(const FieldInfo& info);

// Why value fails check ("must be finite and > 0"); empty when it passes.
std::string fieldCheckFailure(FieldCheck check, double value);
std::string fieldCheckFailure(FieldCheck check, const std::vector<int>& value);
inline std::string fieldCheckFailure(FieldCheck check, int value) {
  return check == FieldCheck::kPositive && value < 1 ? "must be >= 1" : fieldCheckFailure(check, static_cast<double>(value));
}
inline std::string fieldCheckFailure(FieldCheck, bool) { return {}; }
inline std::string fieldCheckFailure(FieldCheck, std::uint64_t) { return {}; }

// One condition of MpoConfig::condition seen as an on/off field: on when the condition is it.
// Setting it on makes the condition it; setting it off makes a config of that condition normal
// and leaves another condition as it is.
template <typename Value>  // Condition, or const Condition for a const config
struct ConditionSwitch {
  Value* condition;
  Condition which;
  bool on() const { return *condition == which; }
};
template <typename Value>
std::string fieldCheckFailure(FieldCheck, const ConditionSwitch<Value>&) {
  return {};
}

// Calls visit(info, field) for every MpoConfig field in describe(MpoConfig)'s order (the
// checkpoint fingerprint's: do not reorder). Config is MpoConfig or const MpoConfig.
template <typename Config, typename Visitor>
void forEachMpoField(Config& m, Visitor&& visit) {
  static_assert(std::is_same_v<std::remove_const_t<Config>, MpoConfig>, "an MpoConfig");
  visit(FieldInfo{"observation_dim", nullptr, "observation size", FieldCheck::kPositive}, m.observation_dim);
  visit(FieldInfo{"action_dim", nullptr, "action size", FieldCheck::kPositive}, m.action_dim);
  visit(FieldInfo{"policy_layers", nullptr, "policy hidden sizes A,B,...", FieldCheck::kLayers}, m.policy_layers);
  visit(FieldInfo{"critic_layers", nullptr, "critic hidden sizes A,B,...", FieldCheck::kLayers}, m.critic_layers);
  visit(FieldInfo{"init_scale", nullptr, "hidden weights' variance scale", FieldCheck::kPositive}, m.init_scale);
  visit(FieldInfo{"output_init_scale", nullptr, "output weights' variance scale", FieldCheck::kPositive}, m.output_init_scale);
  visit(FieldInfo{"init_stddev", nullptr, "initial policy stddev", FieldCheck::kPositive}, m.init_stddev);
  visit(FieldInfo{"min_stddev", nullptr, "policy stddev floor", FieldCheck::kNonNegative}, m.min_stddev);
  visit(FieldInfo{"num_samples", nullptr, "action samples per state", FieldCheck::kPositive}, m.num_samples);
  visit(FieldInfo{"epsilon", nullptr, "E-step KL bound", FieldCheck::kPositive}, m.epsilon);
  visit(FieldInfo{"epsilon_mean", nullptr, "M-step mean KL bound per action dimension", FieldCheck::kPositive}, m.epsilon_mean);
  visit(FieldInfo{"divide_epsilon_mean_by_action_dim", "--divide-epsilon-mean",
                  "compare each dimension's KL with epsilon_mean / action_dim, 0|1"},
        m.divide_epsilon_mean_by_action_dim);
  visit(FieldInfo{"epsilon_stddev", nullptr, "M-step stddev KL bound", FieldCheck::kPositive}, m.epsilon_stddev);
  visit(FieldInfo{"action_penalization", nullptr, "MO-MPO action penalty, 0|1"}, m.action_penalization);
  visit(FieldInfo{"epsilon_penalty", nullptr, "KL bound of the action penalty", FieldCheck::kPositive}, m.epsilon_penalty);
  visit(FieldInfo{"init_log_temperature", nullptr, "initial raw temperature", FieldCheck::kFinite}, m.init_log_temperature);
  visit(FieldInfo{"init_log_alpha_mean", nullptr, "initial raw mean dual", FieldCheck::kFinite}, m.init_log_alpha_mean);
  visit(FieldInfo{"init_log_alpha_stddev", nullptr, "initial raw stddev dual", FieldCheck::kFinite}, m.init_log_alpha_stddev);
  visit(FieldInfo{"dual_floor", nullptr, "raw duals' lower clamp", FieldCheck::kFinite}, m.dual_floor);
  visit(FieldInfo{"policy_learning_rate", nullptr, "Adam rate of the policy", FieldCheck::kPositive}, m.policy_learning_rate);
  visit(FieldInfo{"critic_learning_rate", nullptr, "Adam rate of the critic", FieldCheck::kPositive}, m.critic_learning_rate);
  visit(FieldInfo{"dual_learning_rate", nullptr, "Adam rate of the duals", FieldCheck::kPositive}, m.dual_learning_rate);
  visit(FieldInfo{"adam_beta1", nullptr, "Adam beta1", FieldCheck::kUnitOpen}, m.adam_beta1);
  visit(FieldInfo{"adam_beta2", nullptr, "Adam beta2", FieldCheck::kUnitOpen}, m.adam_beta2);
  visit(FieldInfo{"adam_epsilon", nullptr, "Adam epsilon", FieldCheck::kPositive}, m.adam_epsilon);
  visit(FieldInfo{"max_gradient_norm", nullptr, "global gradient norm clip", FieldCheck::kPositive}, m.max_gradient_norm);
  visit(FieldInfo{"target_update_period", "--target-period", "learner steps between target copies", FieldCheck::kPositive},
        m.target_update_period);
  visit(FieldInfo{"reset_period", nullptr, "learner steps between resets of the last layers, 0: never",
                  FieldCheck::kNonNegative, false},
        m.reset_period);
  visit(FieldInfo{"reset_layers", nullptr, "linear layers a reset draws afresh, the output layer first",
                  FieldCheck::kPositive, false},
        m.reset_layers);
  visit(FieldInfo{"batch_size", nullptr, "learner batch", FieldCheck::kPositive}, m.batch_size);
  visit(FieldInfo{"discount", nullptr, "discount", FieldCheck::kUnitClosed}, m.discount);
  visit(FieldInfo{"n_step", nullptr, "n-step return length", FieldCheck::kPositive}, m.n_step);
  visit(FieldInfo{"replay_size", nullptr, "replay capacity", FieldCheck::kPositive}, m.replay_size);
  visit(FieldInfo{"min_replay_size", "--min-replay", "transitions before learning starts"}, m.min_replay_size);
  visit(FieldInfo{"samples_per_insert", nullptr, "listed in the checkpoints' fingerprints; not a setting",
                  FieldCheck::kPositive, true, false, "learner_steps_per_env_step (gradient steps per env step)"},
        m.samples_per_insert);
  visit(FieldInfo{"seed", nullptr, "learner and episode seeds"}, m.seed);
  // The condition as three on/off lines (the checkpoints' fingerprints list them so), set by the
  // condition (normal | augmented | mirror_loss | equivariant), not on their own.
  using Value = std::conditional_t<std::is_const_v<Config>, const Condition, Condition>;
  ConditionSwitch<Value> augmentation{&m.condition, Condition::kAugmented};
  ConditionSwitch<Value> mirror_loss{&m.condition, Condition::kMirrorLoss};
  ConditionSwitch<Value> equivariant{&m.condition, Condition::kEquivariant};
  visit(FieldInfo{"augmentation", nullptr, "mirrored data (the augmented condition)", FieldCheck::kAny, true, false},
        augmentation);
  visit(FieldInfo{"mirror_loss", nullptr, "the mirror penalty on the policy mean (the mirror_loss condition)",
                  FieldCheck::kAny, false, false},
        mirror_loss);
  visit(FieldInfo{"mirror_loss_weight", nullptr,
                  "weight of E||mu(M s) - M mu(s)||^2 in the mirror_loss condition, >= 0",
                  FieldCheck::kNonNegative, false},
        m.mirror_loss_weight);
  visit(FieldInfo{"equivariant", nullptr, "symmetrised policy and critic (the equivariant condition)",
                  FieldCheck::kAny, false, false},
        equivariant);
  visit(FieldInfo{"critic_layer_norm", nullptr, "LayerNorm in every hidden layer of the critic, 0|1", FieldCheck::kAny,
                  false},
        m.critic_layer_norm);
  visit(FieldInfo{"critic_atoms", nullptr,
                  "atoms of a categorical critic (Acme's DMPO: 51), 0 or 1: the scalar critic", FieldCheck::kNonNegative,
                  false},
        m.critic_atoms);
  visit(FieldInfo{"critic_value_min", nullptr,
                  "the categorical critic's lowest atom; rewards are in [0, 1], so no Q is below 0", FieldCheck::kFinite,
                  false},
        m.critic_value_min);
  visit(FieldInfo{"critic_value_max", nullptr,
                  "the categorical critic's highest atom; 1 / (1 - discount 0.99) = 100 bounds every Q",
                  FieldCheck::kFinite, false},
        m.critic_value_max);
  visit(FieldInfo{"observation_normalization", nullptr,
                  "normalise every network input observation by the replay's running mean and variance, "
                  "(s - mean) / sqrt(var + 1e-4) clipped to [-10, 10] (SimBa's RSNorm), 0|1",
                  FieldCheck::kAny, false},
        m.observation_normalization);
  visit(FieldInfo{"priority_exponent", nullptr,
                  "prioritised replay: draws in proportion to (|TD error| + 1e-3)^this (Schaul et al.: 0.6); "
                  "0: uniform, at most 1",
                  FieldCheck::kUnitClosed, false},
        m.priority_exponent);
  visit(FieldInfo{"importance_exponent", nullptr,
                  "prioritised replay: the critic's gradient weighted by (N P(i))^-this over the batch's largest "
                  "(Schaul et al.: 0.4 rising to 1); 0: unweighted, 1: the full correction",
                  FieldCheck::kUnitClosed, false},
        m.importance_exponent);
}

// A field's value as describe() and the command line write it (floats with 9 significant digits,
// doubles 17, bools 0/1, lists comma-separated).
std::string fieldText(int value);
std::string fieldText(float value);
std::string fieldText(double value);
std::string fieldText(bool value);
std::string fieldText(std::uint64_t value);
std::string fieldText(const std::vector<int>& value);
template <typename Value>
std::string fieldText(const ConditionSwitch<Value>& value) {
  return value.on() ? "1" : "0";
}

// Parses text into a field; throws std::invalid_argument naming what (the flag or parameter) and
// the text when it is not a value of the field's type (e.g. "1.5" for an integer, "x" for a float).
void parseField(const std::string& what, const std::string& text, int* value);
void parseField(const std::string& what, const std::string& text, float* value);
void parseField(const std::string& what, const std::string& text, double* value);
void parseField(const std::string& what, const std::string& text, bool* value);
void parseField(const std::string& what, const std::string& text, std::uint64_t* value);
void parseField(const std::string& what, const std::string& text, std::vector<int>* value);
void parseField(const std::string& what, const std::string& text, ConditionSwitch<Condition>* value);

}  // namespace quadruped_mpo
