// An agent checkpoint names the settings it was made with: checkpointConfig() rebuilds them, so a
// run resumes (and a tool reads it) whatever today's defaults are; only the fields that shape the
// networks, the replay and the condition must be asked for as they were. A checkpoint written by
// this code is committed (test/fixtures) and must keep loading.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "quadruped_common/atomic_file.h"
#include "quadruped_mpo/agent/checkpoint_config.h"
#include "toy_agent_env.h"

namespace quadruped_mpo {
namespace {

using testing::ToyEnv;
using testing::tinyConfig;

// The committed checkpoint: tinyConfig() with a learning rate of its own, after 6 toy episodes
// (4 training episodes of 10 steps, 2 evaluation ones).
constexpr std::int64_t kFixtureSteps = 40;
const std::string kFixture = std::string(FIXTURE_DIR) + "/agent_tiny.bin";

AgentConfig fixtureConfig() {
  AgentConfig c = tinyConfig();
  c.mpo.policy_learning_rate = 1e-3f;
  return c;
}

class CheckpointConfigTest : public ::testing::Test {
 protected:
  void SetUp() override { path_ = ::testing::TempDir() + "agent_config_" + std::to_string(::getpid()) + ".bin"; }
  void TearDown() override { std::remove(path_.c_str()); }

  // An agent of config after `episodes` toy episodes of 10 steps, saved to path_.
  void saveTrained(const AgentConfig& config, int episodes) {
    Agent agent(config);
    ToyEnv env(10);
    testing::runEpisodes(agent, env, episodes);
    agent.save(path_);
  }

  std::string path_;
};

bool hasEntry(const std::vector<std::string>& taken, const std::string& prefix) {
  return std::any_of(taken.begin(), taken.end(), [&](const std::string& t) { return t.rfind(prefix, 0) == 0; });
}

TEST_F(CheckpointConfigTest, TakesEveryFieldButTheShapesFromTheFile) {
  AgentConfig saved = tinyConfig();
  saved.mpo.policy_learning_rate = 1e-3f;
  saved.mpo.samples_per_insert = 4.0f;  // as the fingerprints of older checkpoints list it
  saved.learner_steps_per_env_step = 0.25;
  saved.exploration_correlation = 0.5f;
  saveTrained(saved, 6);

  // Asked with other values everywhere but in the shapes, as a later default would differ.
  AgentConfig asked = tinyConfig();
  asked.mpo.seed = 99;
  asked.mpo.epsilon = 0.2f;
  asked.learner_steps_per_env_step = 0.5;
  asked.evaluation_interval = 3;
  std::vector<std::string> taken;
  const AgentConfig config = checkpointConfig(path_, asked, &taken);
  EXPECT_EQ(agentCheckpointFingerprint(config), readAgentCheckpointFingerprint(path_));
  EXPECT_EQ(config.mpo.seed, 7u);
  EXPECT_EQ(config.mpo.policy_learning_rate, 1e-3f);
  EXPECT_EQ(config.mpo.epsilon, tinyConfig().mpo.epsilon);
  EXPECT_EQ(config.learner_steps_per_env_step, 0.25);
  EXPECT_EQ(config.exploration_correlation, 0.5f);
  EXPECT_EQ(config.evaluation_interval, 2);
  for (const char* field : {"seed=7 (asked: 99)", "policy_learning_rate=", "epsilon=", "samples_per_insert=",
                            "learner_steps_per_env_step=", "exploration_correlation=", "evaluation_interval="}) {
    EXPECT_TRUE(hasEntry(taken, field)) << field;
  }
  EXPECT_FALSE(hasEntry(taken, "batch_size=")) << "batch_size was asked as it was saved";

  // An agent of the rebuilt config loads the file and goes on as the saved one did.
  Agent resumed(config);
  resumed.load(path_);
  EXPECT_EQ(resumed.episodes(), 6);
  EXPECT_EQ(resumed.environmentSteps(), 40);
  ToyEnv env(10);
  testing::runEpisodes(resumed, env, 2);
  EXPECT_GT(resumed.gradientSteps(), 0);
}

TEST_F(CheckpointConfigTest, RefusesAShapeOrConditionThatDiffersByName) {
  saveTrained(tinyConfig(), 3);
  struct Case {
    const char* field;
    void (*change)(AgentConfig&);
  };
  const Case cases[] = {
      {"policy_layers", [](AgentConfig& c) { c.mpo.policy_layers = {16}; }},
      {"critic_layers", [](AgentConfig& c) { c.mpo.critic_layers = {8, 8}; }},
      {"replay_size", [](AgentConfig& c) { c.mpo.replay_size = 2000; }},
      {"observation_dim", [](AgentConfig& c) { c.mpo.observation_dim = 5; }},
      {"augmentation", [](AgentConfig& c) { c.mpo.condition = Condition::kAugmented; }},
  };
  for (const Case& k : cases) {
    AgentConfig asked = tinyConfig();
    k.change(asked);
    try {
      checkpointConfig(path_, asked);
      ADD_FAILURE() << k.field << ": no exception";
    } catch (const std::runtime_error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(k.field), std::string::npos) << message;
      EXPECT_NE(message.find(path_), std::string::npos) << message;
    }
  }
}

// A checkpoint read alone: every field the file's, the shapes too.
TEST_F(CheckpointConfigTest, AloneEveryFieldIsTheFiles) {
  AgentConfig saved = tinyConfig();
  saved.mpo.policy_layers = {12, 6};
  saved.mpo.replay_size = 700;
  saved.mpo.condition = Condition::kAugmented;
  Agent agent(saved, testing::toyMirror());
  ToyEnv env(10);
  testing::runEpisodes(agent, env, 3);
  agent.save(path_);
  AgentConfig config = checkpointConfig(path_);
  EXPECT_EQ(agentCheckpointFingerprint(config), readAgentCheckpointFingerprint(path_));
  // Not recorded (the Move environment's, 47, by default): the toy observation's.
  config.upright_index = tinyConfig().upright_index;
  EXPECT_EQ(config.mpo.policy_layers, (std::vector<int>{12, 6}));
  EXPECT_EQ(config.mpo.condition, Condition::kAugmented);
  Agent loaded(config, testing::toyMirror());
  EXPECT_NO_THROW(loaded.load(path_));
}

TEST_F(CheckpointConfigTest, DamagedOrMissingFilesAreRefusedByName) {
  saveTrained(tinyConfig(), 2);
  std::string bytes = quadruped_common::readWholeFile(path_);
  bytes[40] ^= 0x5a;
  quadruped_common::writeFileAtomically(path_, bytes);
  try {
    checkpointConfig(path_, tinyConfig());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("CRC-32"), std::string::npos) << e.what();
  }
  EXPECT_THROW(checkpointConfig(path_ + ".missing", tinyConfig()), std::runtime_error);
}

// The committed checkpoint loads into an agent of tinyConfig()'s shapes, whatever the defaults of
// the other fields are today. QUADRUPED_MPO_WRITE_FIXTURES=1 writes it anew (after a format change).
TEST_F(CheckpointConfigTest, TheCommittedCheckpointStillLoads) {
  if (std::getenv("QUADRUPED_MPO_WRITE_FIXTURES") != nullptr) {
    Agent agent(fixtureConfig());
    ToyEnv env(10);
    testing::runEpisodes(agent, env, 6);
    agent.save(kFixture);
  }
  AgentConfig asked = tinyConfig();
  asked.mpo.policy_learning_rate = 5e-4f;
  std::vector<std::string> taken;
  const AgentConfig config = checkpointConfig(kFixture, asked, &taken);
  EXPECT_EQ(config.mpo.policy_learning_rate, 1e-3f);
  EXPECT_TRUE(hasEntry(taken, "policy_learning_rate=")) << "the fixture's own learning rate";
  Agent agent(config);
  agent.load(kFixture);
  EXPECT_EQ(agent.environmentSteps(), kFixtureSteps);
  ToyEnv env(10);
  testing::runEpisodes(agent, env, 1);  // a training episode: the 7th after every second one's evaluation
  EXPECT_EQ(agent.environmentSteps(), kFixtureSteps + 10);
}

}  // namespace
}  // namespace quadruped_mpo
