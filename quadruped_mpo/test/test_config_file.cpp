// Settings as data (config_file.h): the presets are YAML files whose every key is a field of the
// tables and whose values validate; a user's file sets fields by name, train_move's --config reads
// it between the preset and the flags; a bad file is refused naming the file and the key, and
// nothing changes.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "quadruped_mpo/agent/agent_fields.h"
#include "quadruped_common/atomic_file.h"
#include "quadruped_mpo/agent/config_file.h"
#include "quadruped_mpo/agent/settings_file.h"
#include "quadruped_mpo/experiment/experiment_arguments.h"
#include "quadruped_mpo/agent/presets.h"

namespace quadruped_mpo {
namespace {

class ConfigFileTest : public ::testing::Test {
 protected:
  void SetUp() override { path_ = ::testing::TempDir() + "config_" + std::to_string(::getpid()) + ".yaml"; }
  void TearDown() override { std::remove(path_.c_str()); }
  void write(const std::string& text) { std::ofstream(path_) << text; }
  std::string path_;
};

TEST_F(ConfigFileTest, EveryPresetFileSetsKnownFieldsThatValidate) {
  EXPECT_EQ(presetNames().front(), "default");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(presetDirectory())) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    AgentConfig config;
    EXPECT_NO_THROW(applyConfigFile(entry.path().string(), &config)) << entry.path();
    EXPECT_NO_THROW(config.validate()) << entry.path();
    EXPECT_NO_THROW(presetConfig(entry.path().stem().string())) << entry.path();
  }
  EXPECT_GE(files, 2);
  // The default preset is the tables' defaults: it sets nothing.
  EXPECT_EQ(describe(presetConfig("default")), describe(AgentConfig()));
}

// run_study.py's presets (launch_scripts/config/study/): their settings are fields of the tables
// that validate and move away from the defaults (a setting restating its default is not one).
TEST_F(ConfigFileTest, EveryStudyPresetsSettingsAreFieldsThatValidate) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(presetDirectory() + "/study")) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    AgentConfig config;
    EXPECT_NO_THROW(applyConfigFile(entry.path().string(), &config, "settings")) << entry.path();
    EXPECT_NO_THROW(config.validate()) << entry.path();
    // Each key on its own changes its field.
    const AgentConfig defaults;
    std::ifstream in(entry.path());
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("  ", 0) != 0 || line.find(':') == std::string::npos || line.find("settings") != std::string::npos) continue;
      const std::string key = line.substr(2, line.find(':') - 2);
      bool differs = true;
      forEachAgentField(defaults, [&](const FieldInfo& info, const auto& default_value) {
        if (key != info.name) return;
        forEachAgentField(config, [&](const FieldInfo& other, const auto& value) {
          if (other.name == info.name) differs = fieldText(value) != fieldText(default_value);
        });
      });
      EXPECT_TRUE(differs) << entry.path() << ": " << key << " restates its default";
    }
  }
  EXPECT_EQ(files, 3) << "small, study, defaults";
  AgentConfig config;
  EXPECT_THROW(applyConfigFile(presetDirectory() + "/study/small.yaml", &config), std::invalid_argument)
      << "the whole file is no settings file: its grid is not a field";
}

TEST_F(ConfigFileTest, AFileSetsFieldsByNameAndTrainMoveReadsIt) {
  write("critic_layers: [256, 256]\nlearner_steps_per_env_step: 1\ndivide_epsilon_mean_by_action_dim: true\n"
        "evaluation_interval: 10\npolicy_layers: 32,32\n");
  AgentConfig config;
  applyConfigFile(path_, &config);
  EXPECT_EQ(config.mpo.critic_layers, (std::vector<int>{256, 256}));
  EXPECT_EQ(config.mpo.policy_layers, (std::vector<int>{32, 32}));
  EXPECT_EQ(config.learner_steps_per_env_step, 1.0);
  EXPECT_TRUE(config.mpo.divide_epsilon_mean_by_action_dim);
  EXPECT_EQ(config.evaluation_interval, 10);
  // After the preset, before the flags, wherever --config stands.
  const ExperimentArguments parsed = parseExperimentArguments(
      {"--batch-size", "128", "--config", path_, "--preset", "paper", "--output-dir", "/tmp/unused", "--env-steps", "10"});
  EXPECT_EQ(parsed.config.agent.mpo.critic_layers, (std::vector<int>{256, 256}));
  EXPECT_EQ(parsed.config.agent.mpo.batch_size, 128);
  EXPECT_EQ(parsed.config.agent.mpo.target_update_period, presetConfig("paper").mpo.target_update_period);
  // An empty file sets nothing.
  write("");
  AgentConfig unchanged;
  applyConfigFile(path_, &unchanged);
  EXPECT_EQ(describe(unchanged), describe(AgentConfig()));
}

TEST_F(ConfigFileTest, BadFilesAreRefusedNamingTheFileAndTheKeyAndChangeNothing) {
  const auto refused = [&](const std::string& text, const std::string& part) {
    write(text);
    AgentConfig config;
    config.mpo.n_step = 3;
    try {
      applyConfigFile(path_, &config);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << e.what();
    }
    EXPECT_EQ(config.mpo.n_step, 3) << "changed by a refused file: " << text;
  };
  refused("n_step: 7\nbach_size: 256\n", "bach_size is not a setting");
  refused("n_step: five\n", "n_step takes an integer, not 'five'");
  refused("n_step: 7\nobservation_normalization: 2\n", "observation_normalization takes 0|1");
  refused("n_step: 7\naugmentation: true\n", "augmentation is set by the condition");
  refused("n_step: 7\nsamples_per_insert: 32\n", "samples_per_insert is not a setting: give learner_steps_per_env_step");
  refused("n_step: 7\ncondition: mirrored\n", "condition: condition 'mirrored'");
  refused("- n_step\n- 5\n", "is not a mapping");
  refused("n_step: [1, [2]]\n", "list of lists");
  refused("n_step: 7\n  bad: indentation\n", "config file");
  EXPECT_THROW(parseExperimentArguments({"--config", path_ + ".missing", "--output-dir", "/tmp/u", "--env-steps", "1"}),
               std::invalid_argument);
}

// A run's settings text (settings_file.h) is a config file: its fields and condition set the same
// agent config, its run: mapping is passed over, and a flag given after it wins.
TEST_F(ConfigFileTest, ARunsSettingsTextIsAConfigFileOfTheSameConfig) {
  AgentConfig config = presetConfig("paper");
  config.mpo.condition = Condition::kMirrorLoss;
  config.mpo.mirror_loss_weight = 3.5f;
  config.mpo.policy_layers = {64, 32};
  config.mpo.seed = 12345678901ULL;
  config.mpo.epsilon_mean = 3.3e-3f;
  config.mpo.divide_epsilon_mean_by_action_dim = false;
  config.learner_steps_per_env_step = 0.3;
  write(settingsText(config, {{"task", "run"}, {"sims", "a,b"}}));
  const ExperimentArguments parsed =
      parseExperimentArguments({"--config", path_, "--output-dir", "/tmp/unused", "--env-steps", "10"});
  EXPECT_EQ(describe(parsed.config.agent), describe(config));
  EXPECT_EQ(parsed.config.task, ExperimentConfig().task) << "run: is the driver's, not the agent's";
  EXPECT_EQ(runSettingsOf(quadruped_common::readWholeFile(path_), path_), (RunSettings{{"task", "run"}, {"sims", "a,b"}}));
  EXPECT_EQ(parseExperimentArguments({"--config", path_, "--condition", "augmented", "--output-dir", "/tmp/unused",
                                      "--env-steps", "10"})
                .config.agent.mpo.condition,
            Condition::kAugmented);
  // Inside a section, run: is no setting.
  write("settings:\n  run:\n    task: walk\n");
  AgentConfig unchanged;
  EXPECT_THROW(applyConfigFile(path_, &unchanged, "settings"), std::invalid_argument);
}

}  // namespace
}  // namespace quadruped_mpo
