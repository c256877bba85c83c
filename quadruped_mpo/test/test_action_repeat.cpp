// AgentConfig::action_repeat on the toy environment: an action is held for k steps, one transition
// spans them with their rewards summed, evaluation holds its mean the same way, a foreign action
// ends the hold, a checkpoint lists and restores the setting, and bad values are refused by name.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "quadruped_mpo/agent/agent.h"
#include "quadruped_mpo/agent/checkpoint_config.h"
#include "toy_agent_env.h"

namespace quadruped_mpo {
namespace {

using testing::firstStep;
using testing::kAct;
using testing::kObs;
using testing::runEpisodes;
using testing::tinyConfig;
using testing::ToyEnv;

// n = 1 and no evaluation: each stored transition is one held action's (s, a, R, s').
AgentConfig repeatConfig(int repeat) {
  AgentConfig config = tinyConfig();
  config.mpo.n_step = 1;
  config.mpo.min_replay_size = 1000;  // no learning: the policy stays fixed
  config.evaluation_interval = 0;
  config.action_repeat = repeat;
  return config;
}

TEST(ActionRepeat, AnActionIsHeldForKStepsAndOneTransitionSumsTheirRewards) {
  const int repeat = 3;
  Agent agent(repeatConfig(repeat));
  ToyEnv env(10);  // 10 steps: three whole holds and a last one of a single step
  std::vector<double> obs = env.reset(0);
  std::vector<std::vector<double>> observations{obs};
  std::vector<Eigen::VectorXf> actions{agent.observe(obs.data(), kObs, firstStep())};
  std::vector<double> rewards;
  StepInfo info;
  while (!info.last) {
    obs = env.step(actions.back(), &info);
    observations.push_back(obs);
    rewards.push_back(info.reward);
    actions.push_back(agent.observe(obs.data(), kObs, info));
  }
  // The returned action changes only at steps 0, 3, 6, 9 (and is zeros after the last).
  for (int t = 1; t < 10; ++t) {
    if (t % repeat == 0) {
      EXPECT_NE(actions[t], actions[t - 1]) << "step " << t;
    } else {
      EXPECT_EQ(actions[t], actions[t - 1]) << "step " << t;
    }
  }
  // Four transitions: the holds starting at 0, 3, 6 and the cut one at 9.
  ASSERT_EQ(agent.replay().size(), 4);
  EXPECT_EQ(agent.environmentSteps(), 10);
  for (int j = 0; j < 4; ++j) {
    const Transition tr = agent.replay().at(j);
    const int start = j * repeat, end = std::min(start + repeat, 10);
    double reward = 0;
    for (int t = start; t < end; ++t) reward += rewards[t];
    EXPECT_FLOAT_EQ(tr.reward, static_cast<float>(reward)) << "transition " << j;
    EXPECT_EQ(tr.action, actions[start]) << "transition " << j;
    EXPECT_TRUE(tr.observation.isApprox(
        Eigen::Map<const Eigen::VectorXd>(observations[start].data(), kObs).cast<float>()));
    EXPECT_TRUE(tr.next_observation.isApprox(
        Eigen::Map<const Eigen::VectorXd>(observations[end].data(), kObs).cast<float>()));
    // mpo.discount per action, not per step; the cut end bootstraps as a truncation.
    EXPECT_FLOAT_EQ(tr.discount, static_cast<float>(tinyConfig().mpo.discount)) << "transition " << j;
  }
}

TEST(ActionRepeat, OneChoosesAnActionEveryStep) {
  Agent agent(repeatConfig(1));
  ToyEnv env(12);
  std::vector<Eigen::VectorXf> actions;
  runEpisodes(agent, env, 1, [&](const StepInfo& info, const Eigen::VectorXf& a) {
    if (!info.last) actions.push_back(a);
  });
  // A fresh sample at every step, and a transition per step.
  for (size_t t = 1; t < actions.size(); ++t) EXPECT_NE(actions[t], actions[t - 1]) << "step " << t;
  EXPECT_EQ(agent.replay().size(), 12);
}

TEST(ActionRepeat, EvaluationHoldsTheMeanForKStepsAndReturnsEveryStepsReward) {
  AgentConfig config = repeatConfig(2);
  config.evaluation_interval = 1;
  config.evaluation_episodes = 1;
  Agent agent(config);
  ToyEnv env(7);
  runEpisodes(agent, env, 1);  // training
  ASSERT_TRUE(agent.evaluating());
  std::vector<Eigen::VectorXf> actions;
  double sum = 0;
  std::vector<double> obs = env.reset(1);
  StepInfo info = firstStep();
  actions.push_back(agent.observe(obs.data(), kObs, info));
  while (!info.last) {
    obs = env.step(actions.back(), &info);
    sum += info.reward;
    actions.push_back(agent.observe(obs.data(), kObs, info));
  }
  for (int t = 1; t < 7; ++t) {
    if (t % 2 == 1) EXPECT_EQ(actions[t], actions[t - 1]) << "step " << t;
  }
  EXPECT_NE(actions[2], actions[1]);  // a new mean at the new state
  StatisticsRow row, last;
  while (agent.popRow(&row)) last = row;
  ASSERT_TRUE(last.evaluation);
  EXPECT_NEAR(last.evaluation_return, sum, 1e-9);
  EXPECT_EQ(last.episode_steps, 7);
  EXPECT_EQ(agent.evaluationSteps(), 7);
}

Eigen::VectorXf asFloat(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())).cast<float>();
}

TEST(ActionRepeat, AForeignActionEndsTheHoldAndTheNextStepChoosesAfresh) {
  Agent agent(repeatConfig(4));
  ToyEnv env(10);
  std::vector<double> obs = env.reset(0);
  const Eigen::VectorXf first = agent.observe(obs.data(), kObs, firstStep());
  StepInfo info;
  // Step 1: reached by the held action.
  obs = env.step(first, &info);
  const Eigen::VectorXf reached = asFloat(obs);
  EXPECT_EQ(agent.observe(obs.data(), kObs, info), first);  // held
  // Step 2: reached by another action.
  obs = env.step(first, &info);
  info.foreign_action = true;
  const Eigen::VectorXf after = agent.observe(obs.data(), kObs, info);
  EXPECT_NE(after, first);  // chosen afresh at the step the foreign action reached
  // The one held step before it became a shorter transition to the observation it reached;
  // nothing spans the foreign step.
  ASSERT_EQ(agent.replay().size(), 1);
  EXPECT_TRUE(agent.replay().at(0).next_observation == reached);
  EXPECT_EQ(agent.replay().at(0).action, first);
  EXPECT_EQ(agent.foreignSteps(), 1);
}

TEST(ActionRepeat, AnEpisodeCutMidHoldKeepsTheHeldStepsAsAShorterTransition) {
  Agent agent(repeatConfig(4));
  ToyEnv env(10);
  std::vector<double> obs = env.reset(0);
  const Eigen::VectorXf first = agent.observe(obs.data(), kObs, firstStep());
  StepInfo info;
  double reward = 0;
  for (int t = 0; t < 2; ++t) {
    obs = env.step(first, &info);
    reward += info.reward;
    agent.observe(obs.data(), kObs, info);
  }
  const Eigen::VectorXf reached = asFloat(obs);
  // A first step now: the sim restarted, the episode is cut two steps into its hold.
  obs = env.reset(1);
  const Eigen::VectorXf second = agent.observe(obs.data(), kObs, firstStep());
  ASSERT_EQ(agent.replay().size(), 1);
  EXPECT_TRUE(agent.replay().at(0).next_observation == reached);
  EXPECT_FLOAT_EQ(agent.replay().at(0).reward, static_cast<float>(reward));
  EXPECT_EQ(agent.interruptedEpisodes(), 1);
  // The same for a shutdown's cut, one step into the next hold.
  obs = env.step(second, &info);
  agent.observe(obs.data(), kObs, info);
  agent.interruptEpisode();
  EXPECT_EQ(agent.replay().size(), 2);
  EXPECT_TRUE(agent.replay().at(1).next_observation == asFloat(obs));
}

TEST(ActionRepeat, ATakenActionThatDiffersFromTheHeldOneEndsTheHold) {
  Agent agent(repeatConfig(3));
  ToyEnv env(9);
  std::vector<double> obs = env.reset(0);
  agent.observe(obs.data(), kObs, firstStep());
  StepInfo info;
  const Eigen::Vector2f a(0.3f, -0.2f), b(-0.5f, 0.1f);
  // Steps 1 and 2 by a, then b from step 2 on: the hold of a ends after its one step.
  agent.setTakenAction(a.data(), kAct);
  obs = env.step(a, &info);
  agent.observe(obs.data(), kObs, info);
  const Eigen::VectorXf reached = asFloat(obs);
  agent.setTakenAction(a.data(), kAct);  // the same action: the hold goes on
  EXPECT_EQ(agent.replay().size(), 0);
  agent.setTakenAction(b.data(), kAct);
  ASSERT_EQ(agent.replay().size(), 1);
  EXPECT_EQ(agent.replay().at(0).action, Eigen::VectorXf(a));
  EXPECT_TRUE(agent.replay().at(0).next_observation == reached);
  for (int t = 0; t < 3; ++t) {
    agent.setTakenAction(b.data(), kAct);
    obs = env.step(b, &info);
    agent.observe(obs.data(), kObs, info);
  }
  // b's three steps, one transition.
  ASSERT_EQ(agent.replay().size(), 2);
  EXPECT_EQ(agent.replay().at(1).action, Eigen::VectorXf(b));
  EXPECT_TRUE(agent.replay().at(1).observation == reached);
}

TEST(ActionRepeat, ACheckpointListsTheRepeatAndAResumeTakesIt) {
  const std::string path = "/tmp/test_action_repeat_" + std::to_string(::getpid()) + ".bin";
  AgentConfig config = repeatConfig(2);
  config.mpo.min_replay_size = 20;
  Agent original(config);
  ToyEnv env(20);
  runEpisodes(original, env, 3);
  original.save(path);
  std::vector<Eigen::VectorXf> after_save;
  runEpisodes(original, env, 2, [&](const StepInfo&, const Eigen::VectorXf& a) { after_save.push_back(a); });

  // The fingerprint names it (and, at 1, does not).
  EXPECT_NE(agentCheckpointFingerprint(config).find("action_repeat=2\n"), std::string::npos);
  EXPECT_EQ(agentCheckpointFingerprint(repeatConfig(1)).find("action_repeat"), std::string::npos);
  // A resume asked with another repeat gets the checkpoint's, and says so.
  std::vector<std::string> taken;
  const AgentConfig restored = checkpointConfig(path, repeatConfig(1), &taken);
  EXPECT_EQ(restored.action_repeat, 2);
  ASSERT_EQ(taken.size(), 2u);  // min_replay_size and action_repeat
  EXPECT_NE(taken[1].find("action_repeat=2 (asked: 1)"), std::string::npos) << taken[1];
  // The resumed agent acts as the original did.
  Agent resumed(restored);
  resumed.load(path);
  std::vector<Eigen::VectorXf> resumed_actions;
  runEpisodes(resumed, env, 2, [&](const StepInfo&, const Eigen::VectorXf& a) { resumed_actions.push_back(a); });
  EXPECT_EQ(after_save, resumed_actions);
  EXPECT_GT(original.gradientSteps(), 0);
  std::remove(path.c_str());
}

TEST(ActionRepeat, ZeroNegativeAndHugeRepeatsAreRefusedByName) {
  for (int bad : {0, -2, AgentConfig::kMaxActionRepeat + 1}) {
    AgentConfig config = tinyConfig();
    config.action_repeat = bad;
    try {
      config.validate();
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("action_repeat = " + std::to_string(bad)), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace quadruped_mpo
