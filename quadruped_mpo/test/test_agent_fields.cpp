// The table of the agent's hyper-parameters (mpo_fields.h, agent_fields.h) and what is made from
// it: describe() (the checkpoint fingerprint's text, which must not change for a field that did
// not), train_move's options and their errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <set>
#include <type_traits>
#include <string>
#include <vector>

#include "quadruped_mpo/agent/agent_fields.h"
#include "quadruped_mpo/experiment/experiment_arguments.h"

namespace quadruped_mpo {
namespace {

TEST(AgentFields, NamesAndFlagsAreUniqueAndEveryFieldIsDescribed) {
  std::set<std::string> names, flags;
  const AgentConfig config;
  const std::string text = describe(config);
  // Every field away from its default, in one of two configs (one condition each).
  AgentConfig changed;
  changed.mpo.condition = Condition::kMirrorLoss;
  changed.mpo.critic_layer_norm = changed.mpo.observation_normalization = true;
  changed.mpo.reset_period = 2000;
  changed.mpo.reset_layers = 2;
  changed.mpo.critic_atoms = 51;
  changed.mpo.critic_value_min = -10.0f;
  changed.mpo.critic_value_max = 110.0f;
  changed.mpo.mirror_loss_weight = 0.5f;
  changed.mpo.priority_exponent = 0.6f;
  changed.mpo.importance_exponent = 1.0f;
  AgentConfig equivariant = changed;
  equivariant.mpo.condition = Condition::kEquivariant;
  const std::string changed_text = describe(changed) + describe(equivariant);
  int fields = 0;
  forEachAgentField(config, [&](const FieldInfo& info, const auto&) {
    ++fields;
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    if (info.option) EXPECT_TRUE(flags.insert(flagOf(info)).second) << flagOf(info);
    if (info.alias != nullptr) EXPECT_TRUE(flags.insert(info.alias).second) << info.alias;
    // ("name=" is no other name's tail: the match is the field's own line.)
    const std::string line = std::string(info.name) + "=";
    // A field added after checkpoints were written is listed only when set (their fingerprints).
    EXPECT_EQ(text.find(line) != std::string::npos, info.listed_at_default) << info.name;
    EXPECT_NE(changed_text.find(line), std::string::npos) << info.name;
  });
  EXPECT_EQ(fields, 53);  // 47 of MpoConfig, 6 of AgentConfig: a new field is added to the table
}

// The text of the default config's learner fingerprint (checkpoints compare it line by line): a
// change here makes every saved checkpoint unreadable, so it changes only with a field.
TEST(AgentFields, TheDefaultDescriptionIsStable) {
  EXPECT_EQ(describe(MpoConfig()),
            "observation_dim=78\naction_dim=12\npolicy_layers=64,64\ncritic_layers=128,128\ninit_scale=0.333000004\n"
            "output_init_scale=9.99999975e-05\ninit_stddev=0.699999988\nmin_stddev=9.99999997e-07\nnum_samples=20\n"
            "epsilon=0.100000001\nepsilon_mean=0.00999999978\ndivide_epsilon_mean_by_action_dim=0\n"
            "epsilon_stddev=9.99999997e-07\naction_penalization=1\nepsilon_penalty=0.00100000005\n"
            "init_log_temperature=10\ninit_log_alpha_mean=10\ninit_log_alpha_stddev=1000\ndual_floor=-18\n"
            "policy_learning_rate=0.000300000014\ncritic_learning_rate=0.000300000014\ndual_learning_rate=0.00999999978\n"
            "adam_beta1=0.899999976\nadam_beta2=0.999000013\nadam_epsilon=9.99999994e-09\nmax_gradient_norm=40\n"
            "target_update_period=100\nbatch_size=256\ndiscount=0.99000001\nn_step=5\nreplay_size=1000000\n"
            "min_replay_size=1000\nsamples_per_insert=128\nseed=0\naugmentation=0\n");
  // The fields of the conditions beyond the paper follow when set, in the table's order.
  const std::string head = describe(MpoConfig());
  MpoConfig mirror_loss;
  mirror_loss.condition = Condition::kMirrorLoss;
  mirror_loss.mirror_loss_weight = 0.25f;
  EXPECT_EQ(describe(mirror_loss), head + "mirror_loss=1\nmirror_loss_weight=0.25\n");
  MpoConfig equivariant;
  equivariant.condition = Condition::kEquivariant;
  EXPECT_EQ(describe(equivariant), head + "equivariant=1\n");
}

TEST(AgentFields, ConditionsAreParsedByNameAndReadAsTheirSwitches) {
  for (Condition c : {Condition::kNormal, Condition::kAugmented, Condition::kMirrorLoss, Condition::kEquivariant}) {
    EXPECT_EQ(parseCondition(toString(c)), c) << toString(c);
    MpoConfig mpo;
    mpo.condition = c;
    EXPECT_NO_THROW(mpo.validate()) << toString(c);
    // The fingerprint's three lines: the condition's switch on, the others off.
    int on = 0;
    const MpoConfig& view = mpo;
    forEachMpoField(view, [&](const FieldInfo& info, const auto& field) {
      if constexpr (std::is_same_v<std::decay_t<decltype(field)>, ConditionSwitch<const Condition>>) {
        if (fieldText(field) == "1") {
          ++on;
          EXPECT_EQ(std::string(info.name), c == Condition::kAugmented ? "augmentation" : toString(c));
        }
      }
    });
    EXPECT_EQ(on, c == Condition::kNormal ? 0 : 1) << toString(c);
  }
  // A switch read from a checkpoint's lines: on sets its condition, off clears only its own.
  MpoConfig mpo;
  forEachMpoField(mpo, [&](const FieldInfo& info, auto& field) {
    if constexpr (std::is_same_v<std::decay_t<decltype(field)>, ConditionSwitch<Condition>>) {
      if (std::string(info.name) == "mirror_loss") parseField(info.name, "1", &field);
    }
  });
  EXPECT_EQ(mpo.condition, Condition::kMirrorLoss);
  forEachMpoField(mpo, [&](const FieldInfo& info, auto& field) {
    if constexpr (std::is_same_v<std::decay_t<decltype(field)>, ConditionSwitch<Condition>>) {
      if (std::string(info.name) != "mirror_loss") parseField(info.name, "0", &field);
    }
  });
  EXPECT_EQ(mpo.condition, Condition::kMirrorLoss) << "another switch's 0 leaves the condition";
  const std::vector<std::string> base{"--output-dir", "/tmp/unused", "--env-steps", "10"};
  std::vector<std::string> arguments = base;
  arguments.insert(arguments.end(), {"--condition", "mirror_loss", "--mirror-loss-weight", "3.5"});
  const ExperimentArguments parsed = parseExperimentArguments(arguments);
  EXPECT_EQ(parsed.config.agent.mpo.condition, Condition::kMirrorLoss);
  EXPECT_EQ(parsed.config.agent.mpo.mirror_loss_weight, 3.5f);
  arguments = base;
  arguments.insert(arguments.end(), {"--condition", "equivariant"});
  EXPECT_EQ(parseExperimentArguments(arguments).config.agent.mpo.condition, Condition::kEquivariant);
}

TEST(AgentFields, EveryFieldIsAnOptionOfTrainMove) {
  // Each field with a flag, set to a value other than its default through that flag.
  AgentConfig expected;
  std::vector<std::string> arguments{"--output-dir", "/tmp/unused", "--env-steps", "10"};
  forEachAgentField(expected, [&](const FieldInfo& info, auto& field) {
    if (!info.option) return;
    using T = std::decay_t<decltype(field)>;
    if constexpr (std::is_same_v<T, bool>) {
      field = !field;
    } else if constexpr (std::is_same_v<T, std::vector<int>>) {
      field.push_back(3);
    } else if constexpr (std::is_same_v<T, float> || std::is_same_v<T, double>) {
      field = field * T(0.5) + T(0.125);
    } else if constexpr (std::is_arithmetic_v<T>) {
      field = field + 1;
    }
    arguments.insert(arguments.end(), {flagOf(info), fieldText(field)});
  });
  // (Values a validation would refuse are fixed up the same way on both sides.)
  expected.mpo.min_replay_size = 7;
  arguments.insert(arguments.end(), {"--min-replay-size", "7"});
  expected.upright_index = 2;
  arguments.insert(arguments.end(), {"--upright-index", "2"});
  ExperimentArguments parsed;
  ASSERT_NO_THROW(parsed = parseExperimentArguments(arguments));
  EXPECT_EQ(describe(parsed.config.agent), describe(expected));
}

// The table's checks are the validation: every field that declares one is refused by its name
// when it holds a value that fails it.
TEST(AgentFields, EveryCheckedFieldIsRefusedByNameWithABadValue) {
  int checked = 0;
  const AgentConfig defaults;
  forEachAgentField(defaults, [&](const FieldInfo& info, const auto& default_value) {
    if (info.check == FieldCheck::kAny) return;
    ++checked;
    AgentConfig config;
    forEachAgentField(config, [&](const FieldInfo& other, auto& field) {
      if (std::string(other.name) != info.name) return;
      using T = std::decay_t<decltype(field)>;
      if constexpr (std::is_same_v<T, std::vector<int>>) {
        field = {};
      } else if constexpr (std::is_floating_point_v<T>) {
        field = info.check == FieldCheck::kFinite ? std::numeric_limits<T>::infinity() : T(-1);
        if (info.check == FieldCheck::kUnitOpen) field = T(1);
      } else if constexpr (std::is_same_v<T, int>) {
        field = info.check == FieldCheck::kNonNegative ? -1 : 0;
      }
    });
    try {
      config.validate();
      ADD_FAILURE() << info.name << " accepted a bad value (default " << fieldText(default_value) << ")";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string(info.name) + " = "), std::string::npos) << e.what();
    }
  });
  EXPECT_GE(checked, 30);
}

// A field's flag is its name; the older spellings still set it, with a warning naming the new one.
TEST(AgentFields, FlagsAreTheFieldNamesAndOldSpellingsWarn) {
  const std::vector<std::string> base{"--output-dir", "/tmp/unused", "--env-steps", "10"};
  std::vector<std::string> arguments = base;
  arguments.insert(arguments.end(), {"--target-period", "250", "--min-replay", "50", "--divide-epsilon-mean", "1",
                                     "--eval-interval", "3", "--eval-episodes", "4"});
  const ExperimentArguments old = parseExperimentArguments(arguments);
  EXPECT_EQ(old.config.agent.mpo.target_update_period, 250);
  EXPECT_EQ(old.config.agent.mpo.min_replay_size, 50);
  EXPECT_TRUE(old.config.agent.mpo.divide_epsilon_mean_by_action_dim);
  EXPECT_EQ(old.config.agent.evaluation_interval, 3);
  EXPECT_EQ(old.config.agent.evaluation_episodes, 4);
  ASSERT_EQ(old.warnings.size(), 5u);
  EXPECT_EQ(old.warnings[0], "--target-period is an older spelling of --target-update-period");
  EXPECT_EQ(old.warnings[4], "--eval-episodes is an older spelling of --evaluation-episodes");
  arguments = base;
  arguments.insert(arguments.end(), {"--target-update-period", "250", "--min-replay-size", "50",
                                     "--divide-epsilon-mean-by-action-dim", "1", "--evaluation-interval", "3",
                                     "--evaluation-episodes", "4"});
  const ExperimentArguments current = parseExperimentArguments(arguments);
  EXPECT_TRUE(current.warnings.empty());
  EXPECT_EQ(describe(current.config.agent), describe(old.config.agent));
  // The update ratio given the older way (an arguments.txt of the runs under doc/ holds it):
  // samples_per_insert / batch_size gradient steps per env step, whichever flag comes first.
  arguments = base;
  arguments.insert(arguments.end(), {"--samples-per-insert", "32", "--batch-size", "128"});
  const ExperimentArguments ratio = parseExperimentArguments(arguments);
  EXPECT_DOUBLE_EQ(ratio.config.agent.learner_steps_per_env_step, 0.25);
  EXPECT_EQ(ratio.config.agent.mpo.samples_per_insert, AgentConfig().mpo.samples_per_insert);
  ASSERT_EQ(ratio.warnings.size(), 1u);
  EXPECT_NE(ratio.warnings[0].find("--learner-steps-per-env-step"), std::string::npos) << ratio.warnings[0];
  // Every option's flag is "--" and its name, '_' as '-'; the usage lists those, not the aliases.
  const std::string usage = experimentUsage();
  const AgentConfig defaults;
  forEachAgentField(defaults, [&](const FieldInfo& info, const auto&) {
    if (!info.option) return;
    std::string expected = std::string("--") + info.name;
    std::replace(expected.begin(), expected.end(), '_', '-');
    EXPECT_EQ(flagOf(info), expected);
    EXPECT_NE(usage.find("  " + expected + " "), std::string::npos) << expected;
    if (info.alias != nullptr) EXPECT_EQ(usage.find(std::string(info.alias) + " "), std::string::npos) << info.alias;
  });
}

TEST(AgentFields, BadOptionValuesAreRefusedByName) {
  const auto refused = [](std::vector<std::string> arguments, const std::string& message) {
    arguments.insert(arguments.end(), {"--output-dir", "/tmp/unused", "--env-steps", "10"});
    try {
      parseExperimentArguments(arguments);
      ADD_FAILURE() << "accepted: " << arguments[0] << " " << arguments[1];
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  refused({"--batch-size", "1.5"}, "--batch-size takes an integer, not '1.5'");
  refused({"--seed", "-1"}, "--seed takes an integer >= 0, not '-1'");
  refused({"--divide-epsilon-mean-by-action-dim", "2"}, "--divide-epsilon-mean-by-action-dim takes 0|1");
  refused({"--epsilon-mean", "small"}, "--epsilon-mean takes a number, not 'small'");
  refused({"--policy-layers", "64,x"}, "--policy-layers takes an integer, not 'x'");
  refused({"--bach-size", "256"}, "unknown argument '--bach-size'");
  refused({"--checkpoint-interval", "4"}, "--checkpoint-every N (env steps)");
  // A value of the right type that the config refuses: named by its field.
  refused({"--target-update-period", "0"}, "target_update_period = 0");
  refused({"--condition", "mirror_loss", "--mirror-loss-weight", "-0.5"}, "mirror_loss_weight = -0.5 is invalid");
  refused({"--condition", "mirror_loss", "--mirror-loss-weight", "nan"}, "mirror_loss_weight = nan is invalid");
  refused({"--mirror-loss-weight", "heavy"}, "--mirror-loss-weight takes a number, not 'heavy'");
  refused({"--condition", "symmetric"}, "condition 'symmetric' is unknown: expected normal, augmented, mirror_loss");
}

}  // namespace
}  // namespace quadruped_mpo
