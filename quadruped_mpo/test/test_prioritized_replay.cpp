// Prioritised replay (priority_exponent > 0): the sum tree, draws in proportion to the priorities,
// importance weights, priority updates that skip evicted ids, a blob that restores the very draws
// (a wrapped ring too), the learner's TD errors and weighted critic gradient, and the agent that
// joins them: priorities set after each update, exact resume, refusals by name.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "quadruped_common/crc32.h"
#include "quadruped_mpo/agent/agent.h"
#include "quadruped_mpo/agent/checkpoint_config.h"
#include "quadruped_mpo/core/replay_buffer.h"
#include "quadruped_mpo/core/sum_tree.h"
#include "toy_agent_env.h"
#include "toy_tasks.h"

namespace quadruped_mpo {
namespace {

// A replay of observation 1, action 1, whose transition k holds observation k.
ReplayBuffer numberedReplay(int64_t capacity, int64_t count, double alpha) {
  ReplayBufferConfig config;
  config.capacity = capacity;
  config.min_size = 1;
  config.chunk_size = 4;
  config.priority_exponent = alpha;
  ReplayBuffer replay(1, 1, config);
  for (int64_t k = 0; k < count; ++k) {
    const Eigen::VectorXf x = Eigen::VectorXf::Constant(1, static_cast<float>(k));
    replay.add(x, x, 0.0f, 1.0f, x);
  }
  return replay;
}

TEST(SumTree, FindsTheLeafWhosePrefixSpanHoldsTheMassAndSumsAreOrderFree) {
  SumTree tree(5);  // padded to 8 leaves
  tree.set(0, 1.0);
  tree.set(2, 3.0);
  tree.set(4, 0.5);
  EXPECT_DOUBLE_EQ(tree.total(), 4.5);
  EXPECT_EQ(tree.find(0.0), 0);
  EXPECT_EQ(tree.find(0.999), 0);
  EXPECT_EQ(tree.find(1.0), 2);
  EXPECT_EQ(tree.find(3.999), 2);
  EXPECT_EQ(tree.find(4.0), 4);
  EXPECT_EQ(tree.find(4.5), -1);  // past the total: an empty padding leaf
  // The same leaves set in another order, with detours, give the same sums to the bit.
  SumTree other(5);
  other.set(4, 7.0);
  other.set(4, 0.5);
  other.set(2, 3.0);
  other.set(0, 1.0);
  EXPECT_EQ(other.total(), tree.total());
  EXPECT_THROW(SumTree(0), std::invalid_argument);
}

TEST(PrioritizedReplay, DrawsInProportionToThePrioritiesWithImportanceWeights) {
  ReplayBuffer replay = numberedReplay(16, 4, 1.0);
  // alpha 1: p = |error| + 1e-3. Errors 0, 1, 2, 3 for transitions 0..3.
  replay.updatePriorities({0, 1, 2, 3}, (Eigen::VectorXf(4) << 0.0f, -1.0f, 2.0f, 3.0f).finished());
  EXPECT_NEAR(replay.priorityAt(0), 1e-3, 1e-12);
  EXPECT_NEAR(replay.priorityAt(1), 1.001, 1e-12);  // the sign does not matter
  std::mt19937_64 rng(3);
  TransitionBatch batch;
  std::vector<int> counts(4, 0);
  const int draws = 60000;
  for (int i = 0; i < draws / 100; ++i) {
    replay.sample(&batch, 100, rng);
    for (int j = 0; j < 100; ++j) {
      const int k = static_cast<int>(batch.observation(0, j));
      ++counts[static_cast<std::size_t>(k)];
      EXPECT_EQ(batch.id[static_cast<std::size_t>(j)], k);
    }
  }
  const double total = 1e-3 + 1.001 + 2.001 + 3.001;
  for (int k = 1; k < 4; ++k) {
    const double expected = (k + 1e-3) / total;
    EXPECT_NEAR(counts[static_cast<std::size_t>(k)] / static_cast<double>(draws), expected, 0.01) << k;
  }
  // Weights (N P)^-0.4 over the batch's largest: the likeliest draw weighs least, the rarest 1.
  ASSERT_EQ(batch.weight.size(), 100);
  for (int j = 0; j < 100; ++j) {
    const int k = static_cast<int>(batch.observation(0, j));
    const double p = (k + 1e-3) / total;
    const double w = std::pow(4 * p, -0.4);
    double largest = 0;
    for (int i = 0; i < 100; ++i) {
      const int m = static_cast<int>(batch.observation(0, i));
      largest = std::max(largest, std::pow(4 * (m + 1e-3) / total, -0.4));
    }
    EXPECT_NEAR(batch.weight(j), w / largest, 1e-5);
  }
  EXPECT_FLOAT_EQ(batch.weight.maxCoeff(), 1.0f);
}

TEST(PrioritizedReplay, NewTransitionsTakeTheLargestPriorityAndEvictedIdsAreSkipped) {
  ReplayBuffer replay = numberedReplay(4, 4, 0.5);
  EXPECT_DOUBLE_EQ(replay.priorityAt(3), 1.0);  // none set yet: 1
  replay.updatePriorities({2}, Eigen::VectorXf::Constant(1, 15.999f));
  const double p2 = std::pow(15.999 + 1e-3, 0.5);
  EXPECT_NEAR(replay.priorityAt(2), p2, 1e-6);
  // Two more evict ids 0 and 1; the new ones start at the largest priority so far.
  for (int k = 4; k < 6; ++k) {
    const Eigen::VectorXf x = Eigen::VectorXf::Constant(1, static_cast<float>(k));
    replay.add(x, x, 0.0f, 1.0f, x);
  }
  EXPECT_NEAR(replay.priorityAt(3), p2, 1e-6);  // id 5
  // An update naming an evicted id leaves the transition now in its slot alone; NaN is skipped.
  const double before = replay.priorityAt(2);  // id 4, in id 0's old slot
  replay.updatePriorities({0, 4, 5}, (Eigen::VectorXf(3) << 100.0f, NAN, 0.0f).finished());
  EXPECT_EQ(replay.priorityAt(2), before);
  EXPECT_NEAR(replay.priorityAt(3), std::pow(1e-3, 0.5), 1e-9);
  // Refusals by name.
  EXPECT_THROW(replay.updatePriorities({4, 5}, Eigen::VectorXf::Zero(1)), std::invalid_argument);
  ReplayBuffer uniform = numberedReplay(4, 2, 0.0);
  EXPECT_THROW(uniform.updatePriorities({0}, Eigen::VectorXf::Zero(1)), std::logic_error);
  // Exponents outside [0, 1] are refused by name (above 1 the priorities could overflow the sum).
  for (double value : {-1.0, 1.5, static_cast<double>(NAN)}) {
    ReplayBufferConfig bad;
    bad.priority_exponent = value;
    try {
      bad.validate();
      ADD_FAILURE() << "accepted priority_exponent " << value;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("priority_exponent must be in [0, 1]"), std::string::npos) << e.what();
    }
    bad.priority_exponent = 0.6;
    bad.importance_exponent = value;
    EXPECT_THROW(bad.validate(), std::invalid_argument) << "importance_exponent " << value;
  }
}

TEST(PrioritizedReplay, ABlobRestoresTheDrawsOfAWrappedRing) {
  ReplayBuffer replay = numberedReplay(8, 13, 0.6);  // wrapped: ids 5..12 stored, the ring at slot 5
  std::mt19937_64 errors(11);
  for (int round = 0; round < 5; ++round) {
    std::vector<int64_t> ids;
    Eigen::VectorXf e(6);
    for (int j = 0; j < 6; ++j) {
      ids.push_back(5 + static_cast<int64_t>(errors() % 8));
      e(j) = static_cast<float>(errors() % 1000) / 100.0f;
    }
    replay.updatePriorities(ids, e);
  }
  ReplayBuffer copy = numberedReplay(8, 0, 0.6);
  copy.deserialize(replay.serialize());
  for (int64_t i = 0; i < 8; ++i) EXPECT_EQ(copy.priorityAt(i), replay.priorityAt(i)) << i;
  std::mt19937_64 a(5), b(5);
  TransitionBatch ba, bb;
  for (int i = 0; i < 20; ++i) {
    replay.sample(&ba, 32, a);
    copy.sample(&bb, 32, b);
    ASSERT_EQ(ba.observation, bb.observation);
    ASSERT_EQ(ba.weight, bb.weight);
    ASSERT_EQ(ba.id, bb.id);
  }
  // Both then add alike: the new transition takes the same largest priority.
  const Eigen::VectorXf x = Eigen::VectorXf::Constant(1, 13.0f);
  replay.add(x, x, 0.0f, 1.0f, x);
  copy.add(x, x, 0.0f, 1.0f, x);
  EXPECT_EQ(copy.priorityAt(7), replay.priorityAt(7));
  // A uniform blob lacks the priorities: refused, by its size, and the buffer is kept.
  ReplayBuffer uniform = numberedReplay(8, 13, 0.0);
  try {
    copy.deserialize(uniform.serialize());
    ADD_FAILURE() << "a uniform replay's blob was taken by a prioritised one";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  EXPECT_EQ(copy.priorityAt(7), replay.priorityAt(7));
  // A zero priority in a blob with a valid CRC is refused by name.
  std::string blob = replay.serialize();
  const double zero = 0.0;
  const std::size_t crc = blob.size() - 4, last = crc - sizeof(double);
  blob.replace(last, sizeof(double), reinterpret_cast<const char*>(&zero), sizeof(double));
  const uint32_t sum = quadruped_common::crc32(blob.data(), crc);
  blob.replace(crc, 4, reinterpret_cast<const char*>(&sum), 4);
  try {
    copy.deserialize(blob);
    ADD_FAILURE() << "a zero priority was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("priority of record 7"), std::string::npos) << e.what();
  }
}

TEST(PrioritizedReplay, TheLearnersTdErrorsAreTheTargetsMinusTheCriticBeforeItsStep) {
  testing::singleThread();
  const testing::Bandit task = testing::linearBandit();
  MpoLearner learner(testing::smallConfig(task));
  std::mt19937_64 data(4);
  const TransitionBatch batch = testing::banditBatch(task, 16, data);
  Critic<float>::Workspace ws;
  const Eigen::VectorXf before = learner.critic().values(ws, batch.observation, batch.action).row(0).transpose();
  learner.update(batch);
  // Discount 0: the target is the reward.
  ASSERT_EQ(learner.tdErrors().size(), 16);
  EXPECT_TRUE(learner.tdErrors().isApprox(batch.reward - before, 1e-5f));
}

TEST(PrioritizedReplay, ACategoricalCriticsTdErrorsAreAgainstTheTargetClippedToItsSupport) {
  testing::singleThread();
  const testing::Bandit task = testing::linearBandit();
  MpoConfig config = testing::smallConfig(task);
  config.critic_atoms = 11;
  config.critic_value_min = -1.0f;
  config.critic_value_max = 100.0f;
  MpoLearner learner(config);
  std::mt19937_64 data(4);
  const TransitionBatch batch = testing::banditBatch(task, 16, data);  // rewards -||a - f(s)||^2, some below -1
  ASSERT_LT(batch.reward.minCoeff(), -1.0f);
  Critic<float>::Workspace ws;
  const Eigen::VectorXf before = learner.critic().values(ws, batch.observation, batch.action).row(0).transpose();
  learner.update(batch);
  // Discount 0: the target is the reward, clipped to [-1, 100] as the projection clips it.
  EXPECT_TRUE(learner.tdErrors().isApprox(batch.reward.cwiseMax(-1.0f) - before, 1e-5f));
}

TEST(PrioritizedReplay, WeightsScaleTheCriticStepAndUnitWeightsChangeNothing) {
  testing::singleThread();
  const testing::Bandit task = testing::linearBandit();
  std::mt19937_64 data(9);
  const TransitionBatch plain = testing::banditBatch(task, 16, data);
  TransitionBatch ones = plain, skewed = plain;
  ones.weight = Eigen::VectorXf::Ones(16);
  skewed.weight = Eigen::VectorXf::Constant(16, 1e-3f);
  skewed.weight(0) = 1.0f;
  MpoLearner a(testing::smallConfig(task)), b(testing::smallConfig(task)), c(testing::smallConfig(task));
  for (int i = 0; i < 3; ++i) {
    a.update(plain);
    b.update(ones);
    c.update(skewed);
  }
  EXPECT_EQ(a.critic().network().parameters(), b.critic().network().parameters());
  EXPECT_EQ(a.policy().network().parameters(), b.policy().network().parameters());
  // The weights reach the critic only.
  EXPECT_FALSE(a.critic().network().parameters().isApprox(c.critic().network().parameters(), 1e-4f));
  EXPECT_EQ(a.policy().network().parameters(), c.policy().network().parameters());
  // Bad weights are refused by name.
  TransitionBatch bad = plain;
  bad.weight = Eigen::VectorXf::Ones(15);
  EXPECT_THROW(a.update(bad), std::invalid_argument);
  bad.weight = Eigen::VectorXf::Ones(16);
  bad.weight(3) = 0.0f;
  try {
    a.update(bad);
    ADD_FAILURE() << "a zero weight was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("batch.weight(3)"), std::string::npos) << e.what();
  }
}

AgentConfig prioritizedConfig() {
  AgentConfig config = testing::tinyConfig();
  config.mpo.priority_exponent = 0.6f;
  return config;
}

TEST(PrioritizedAgent, UpdatesSetPrioritiesAndAResumeRepeatsTheRunExactly) {
  const std::string path = "/tmp/test_prioritized_replay_" + std::to_string(::getpid()) + ".bin";
  Agent original(prioritizedConfig());
  testing::ToyEnv env(20);
  testing::runEpisodes(original, env, 4);
  ASSERT_GT(original.gradientSteps(), 0);
  // Updated priorities are no longer the new transitions' 1.
  int changed = 0;
  for (int64_t i = 0; i < original.replay().size(); ++i) changed += original.replay().priorityAt(i) != 1.0;
  EXPECT_GT(changed, 0);
  original.save(path);
  std::vector<Eigen::VectorXf> after_save;
  testing::runEpisodes(original, env, 3, [&](const StepInfo&, const Eigen::VectorXf& a) { after_save.push_back(a); });

  // The fingerprint lists the exponent (and a default config does not); a resume takes it.
  EXPECT_NE(agentCheckpointFingerprint(prioritizedConfig()).find("priority_exponent=0.600000024\n"),
            std::string::npos);
  EXPECT_EQ(agentCheckpointFingerprint(testing::tinyConfig()).find("priority_exponent"), std::string::npos);
  std::vector<std::string> taken;
  const AgentConfig restored = checkpointConfig(path, testing::tinyConfig(), &taken);
  EXPECT_FLOAT_EQ(restored.mpo.priority_exponent, 0.6f);
  Agent resumed(restored);
  resumed.load(path);
  std::vector<Eigen::VectorXf> resumed_actions;
  testing::runEpisodes(resumed, env, 3, [&](const StepInfo&, const Eigen::VectorXf& a) { resumed_actions.push_back(a); });
  EXPECT_EQ(after_save, resumed_actions);
  EXPECT_EQ(resumed.gradientSteps(), original.gradientSteps());
  for (int64_t i = 0; i < original.replay().size(); ++i) {
    ASSERT_EQ(resumed.replay().priorityAt(i), original.replay().priorityAt(i)) << i;
  }
  std::remove(path.c_str());
}

TEST(PrioritizedAgent, TheRunDiffersFromUniformReplayAndThePipelinedScheduleIsRefused) {
  Agent uniform(testing::tinyConfig()), prioritized(prioritizedConfig());
  testing::ToyEnv e1(20), e2(20);
  testing::runEpisodes(uniform, e1, 3);
  testing::runEpisodes(prioritized, e2, 3);
  EXPECT_NE(uniform.learner().critic().network().parameters(), prioritized.learner().critic().network().parameters());

  AgentConfig pipelined = prioritizedConfig();
  pipelined.schedule = LearnerSchedule::kPipelined;
  try {
    pipelined.validate();
    ADD_FAILURE() << "prioritised replay was accepted with the pipelined schedule";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("priority_exponent = 0.600000024 is invalid with the pipelined"),
              std::string::npos)
        << e.what();
  }
  AgentConfig negative = testing::tinyConfig();
  negative.mpo.importance_exponent = -0.5f;
  try {
    negative.validate();
    ADD_FAILURE() << "a negative importance_exponent was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("importance_exponent"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace quadruped_mpo
