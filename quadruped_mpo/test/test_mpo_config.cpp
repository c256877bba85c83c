// MpoConfig: the reference defaults validate, and each bad field is refused by name and value.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "quadruped_mpo/core/mpo_config.h"
#include "quadruped_mpo/agent/presets.h"

namespace quadruped_mpo {
namespace {

TEST(MpoConfig, DefaultsAreTheChosenOnesAndThePaperPresetTheReference) {
  // The project's defaults: where the walk ablation (README) departs from the reference.
  const MpoConfig d;
  EXPECT_NO_THROW(d.validate());
  EXPECT_EQ(d.policy_layers, (std::vector<int>{64, 64}));
  EXPECT_EQ(d.critic_layers, (std::vector<int>{128, 128}));
  EXPECT_FLOAT_EQ(d.epsilonMeanPerDimension(), 1e-2f);
  EXPECT_FLOAT_EQ(d.policy_learning_rate, 3e-4f);
  EXPECT_FLOAT_EQ(d.critic_learning_rate, 3e-4f);
  EXPECT_EQ(d.target_update_period, 100);
  EXPECT_DOUBLE_EQ(presetConfig("default").learner_steps_per_env_step, 0.5);  // one gradient step per 2 env steps
  // The paper's MPO: Acme's control-suite defaults with the paper's target period.
  const MpoConfig c = presetConfig("paper").mpo;
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.policy_layers, (std::vector<int>{256, 256, 256}));
  EXPECT_EQ(c.critic_layers, (std::vector<int>{512, 512, 256}));
  EXPECT_EQ(c.num_samples, 20);
  EXPECT_FLOAT_EQ(c.epsilon, 0.1f);
  EXPECT_FLOAT_EQ(c.epsilon_mean, 2.5e-3f);
  EXPECT_FLOAT_EQ(c.epsilonMeanPerDimension(), 2.5e-3f);  // compared with each dimension's KL as it is
  EXPECT_FLOAT_EQ(c.epsilon_stddev, 1e-6f);
  EXPECT_FLOAT_EQ(c.epsilon_penalty, 1e-3f);
  EXPECT_FLOAT_EQ(c.init_log_temperature, 10.0f);
  EXPECT_FLOAT_EQ(c.init_log_alpha_mean, 10.0f);
  EXPECT_FLOAT_EQ(c.init_log_alpha_stddev, 1000.0f);
  EXPECT_FLOAT_EQ(c.policy_learning_rate, 1e-4f);
  EXPECT_FLOAT_EQ(c.critic_learning_rate, 1e-4f);
  EXPECT_FLOAT_EQ(c.dual_learning_rate, 1e-2f);
  EXPECT_FLOAT_EQ(c.max_gradient_norm, 40.0f);
  EXPECT_EQ(c.target_update_period, 250);
  EXPECT_EQ(c.batch_size, 256);
  EXPECT_EQ(c.n_step, 5);
  EXPECT_FLOAT_EQ(c.discount, 0.99f);
  EXPECT_EQ(c.replay_size, 1000000);
  EXPECT_EQ(c.min_replay_size, 1000);
  EXPECT_DOUBLE_EQ(presetConfig("paper").learner_steps_per_env_step, 1.0 / 8);
  EXPECT_EQ(c.condition, Condition::kNormal);
  // Only the fields the project changed differ; an unknown preset is refused by name.
  EXPECT_EQ(presetConfig("default").mpo.policy_layers, d.policy_layers);
  try {
    presetConfig("fast");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'fast'"), std::string::npos) << e.what();
  }
}

TEST(MpoConfig, EachBadFieldIsNamedWithItsValue) {
  struct Case {
    std::function<void(MpoConfig&)> spoil;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](MpoConfig& c) { c.observation_dim = 0; }, "observation_dim = 0"},
      {[](MpoConfig& c) { c.action_dim = -3; }, "action_dim = -3"},
      {[](MpoConfig& c) { c.policy_layers = {}; }, "policy_layers"},
      {[](MpoConfig& c) { c.critic_layers = {512, 0}; }, "critic_layers = 0"},
      {[](MpoConfig& c) { c.num_samples = 0; }, "num_samples = 0"},
      {[](MpoConfig& c) { c.epsilon = -0.1f; }, "epsilon = -0.1"},
      {[](MpoConfig& c) { c.epsilon_mean = 0; }, "epsilon_mean = 0"},
      {[](MpoConfig& c) { c.epsilon_stddev = std::nanf(""); }, "epsilon_stddev = nan"},
      {[](MpoConfig& c) { c.epsilon_penalty = 0; }, "epsilon_penalty = 0"},
      {[](MpoConfig& c) { c.init_log_alpha_stddev = std::numeric_limits<float>::infinity(); }, "init_log_alpha_stddev = inf"},
      {[](MpoConfig& c) { c.policy_learning_rate = 0; }, "policy_learning_rate = 0"},
      {[](MpoConfig& c) { c.critic_learning_rate = -1; }, "critic_learning_rate = -1"},
      {[](MpoConfig& c) { c.dual_learning_rate = 0; }, "dual_learning_rate = 0"},
      {[](MpoConfig& c) { c.adam_beta2 = 1; }, "adam_beta2 = 1"},
      {[](MpoConfig& c) { c.max_gradient_norm = 0; }, "max_gradient_norm = 0"},
      {[](MpoConfig& c) { c.target_update_period = 0; }, "target_update_period = 0"},
      {[](MpoConfig& c) { c.reset_period = -1; }, "reset_period = -1"},
      {[](MpoConfig& c) { c.reset_layers = 0; }, "reset_layers = 0"},
      // More layers than the networks' three linear ones (two hidden and the output).
      {[](MpoConfig& c) { c.reset_layers = 4; }, "reset_layers = 4"},
      {[](MpoConfig& c) { c.critic_layers = {128}, c.reset_layers = 3; }, "reset_layers = 3"},
      {[](MpoConfig& c) { c.batch_size = 0; }, "batch_size = 0"},
      {[](MpoConfig& c) { c.discount = 1.5f; }, "discount = 1.5"},
      {[](MpoConfig& c) { c.n_step = 0; }, "n_step = 0"},
      {[](MpoConfig& c) { c.replay_size = 0; }, "replay_size = 0"},
      {[](MpoConfig& c) { c.min_replay_size = 2000000; }, "min_replay_size = 2000000"},
      {[](MpoConfig& c) { c.samples_per_insert = 0; }, "samples_per_insert = 0"},
      {[](MpoConfig& c) { c.init_stddev = 0; }, "init_stddev = 0"},
      {[](MpoConfig& c) { c.min_stddev = -1; }, "min_stddev = -1"},
      {[](MpoConfig& c) { c.mirror_loss_weight = -0.5f; }, "mirror_loss_weight = -0.5"},
      {[](MpoConfig& c) { c.mirror_loss_weight = std::nanf(""); }, "mirror_loss_weight = nan"},
      {[](MpoConfig& c) { c.mirror_loss_weight = std::numeric_limits<float>::infinity(); }, "mirror_loss_weight = inf"},
  };
  for (const Case& k : cases) {
    MpoConfig c;
    k.spoil(c);
    try {
      c.validate();
      ADD_FAILURE() << "accepted: " << k.message;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("MpoConfig." + k.message), std::string::npos) << e.what();
    }
  }
}

TEST(MpoConfig, DescribeListsEveryFieldOnce) {
  MpoConfig c;
  c.policy_layers = {64, 32};
  const std::string text = describe(c);
  EXPECT_NE(text.find("policy_layers=64,32\n"), std::string::npos);
  EXPECT_NE(text.find("init_log_alpha_stddev=1000\n"), std::string::npos);
  EXPECT_NE(text.find("augmentation=0\n"), std::string::npos);
  MpoConfig d = c;
  d.seed = 5;
  EXPECT_NE(describe(d), text);
}

}  // namespace
}  // namespace quadruped_mpo
