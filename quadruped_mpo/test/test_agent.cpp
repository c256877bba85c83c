// The actor/learner loop on a toy environment with tiny networks: the replay receives the n-step
// adder's output (one transition per step), gradient steps follow the configured ratio once the
// replay is ready, evaluation episodes act with the mean and change nothing, a seed fixes the
// statistics rows, and a checkpoint continues exactly.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "quadruped_common/atomic_file.h"
#include "quadruped_common/crc32.h"
#include "quadruped_common/file_size_limit.h"
#include "quadruped_mpo/agent/agent.h"
#include "quadruped_mpo/agent/training_run.h"
#include "quadruped_common/seeds.h"
#include "toy_agent_env.h"

namespace quadruped_mpo {
namespace {

using testing::firstStep;
using testing::kAct;
using testing::kObs;
using testing::runEpisodes;
using testing::tinyConfig;
using testing::toyMirror;
using testing::ToyEnv;

std::vector<StatisticsRow> popAll(Agent& agent) {
  std::vector<StatisticsRow> rows;
  StatisticsRow row;
  while (agent.popRow(&row)) rows.push_back(row);
  return rows;
}

// Rows compared value by value, NaN equal to NaN, wall-clock rates left out.
void expectSameRows(const std::vector<StatisticsRow>& a, const std::vector<StatisticsRow>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    const std::vector<double> va = statisticsValues(a[i]), vb = statisticsValues(b[i]);
    for (size_t k = 0; k < va.size(); ++k) {
      if (statisticsColumns()[k] == "gradient_steps_per_second") continue;
      if (std::isnan(va[k])) {
        EXPECT_TRUE(std::isnan(vb[k])) << "row " << i << " column " << statisticsColumns()[k];
      } else {
        EXPECT_EQ(va[k], vb[k]) << "row " << i << " column " << statisticsColumns()[k];
      }
    }
    EXPECT_EQ(a[i].replay_size, b[i].replay_size);
    EXPECT_EQ(a[i].evaluation, b[i].evaluation);
  }
}

std::string scratchPath(const std::string& name) {
  return "/tmp/test_agent_" + std::to_string(::getpid()) + "_" + name;
}

TEST(Agent, ReplayGrowsByTheAddersOutputOneTransitionPerStep) {
  AgentConfig config = tinyConfig();
  config.mpo.min_replay_size = 1000;  // no learning: only the replay is watched
  config.evaluation_interval = 0;
  Agent agent(config);
  ToyEnv env(12);
  int step = 0;
  runEpisodes(agent, env, 2, [&](const StepInfo& info, const Eigen::VectorXf&) {
    // Within an episode the adder holds n-1 steps back; the last step flushes them.
    const int in_episode = step % 13;
    const int previous = (step / 13) * 12;
    const int expected = info.last ? previous + 12 : previous + std::max(0, in_episode - (config.mpo.n_step - 1));
    EXPECT_EQ(agent.replaySize(), expected) << "step " << step;
    ++step;
  });
  EXPECT_EQ(agent.environmentSteps(), 24);
  EXPECT_EQ(agent.replaySize(), 24);
  EXPECT_EQ(agent.trainingEpisodes(), 2);
  EXPECT_EQ(agent.gradientSteps(), 0);
}

TEST(Agent, GradientStepsFollowTheRatioOnceTheReplayIsReady) {
  const AgentConfig config = tinyConfig();
  Agent agent(config);
  ToyEnv env(15);
  // Count the training steps taken with a ready replay, as the schedule defines them.
  std::int64_t ready_steps = 0;
  runEpisodes(agent, env, 2, [&](const StepInfo& info, const Eigen::VectorXf&) {
    if (!info.first && agent.replaySize() >= config.mpo.min_replay_size) ++ready_steps;
    EXPECT_EQ(agent.gradientSteps(), static_cast<std::int64_t>(std::floor(0.25 * ready_steps + 1e-9)));
  });
  ASSERT_GT(ready_steps, 5);
  EXPECT_EQ(agent.gradientSteps(), ready_steps / 4);
  // Before the replay was ready there was no update at all.
  const std::vector<StatisticsRow> rows = popAll(agent);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(std::isnan(rows[0].critic_loss));
  EXPECT_TRUE(std::isfinite(rows[1].critic_loss));
  EXPECT_EQ(rows[1].gradient_step, agent.gradientSteps());
}

TEST(Agent, TheRatioIsOneSettingWhateverTheBatch) {
  // One gradient step per 2 env steps by default, at any batch size; samples_per_insert, which
  // the checkpoints' fingerprints list, does not change it.
  AgentConfig config;
  EXPECT_DOUBLE_EQ(config.learner_steps_per_env_step, 0.5);
  config.mpo.batch_size = 512;
  config.mpo.samples_per_insert = 32;
  EXPECT_DOUBLE_EQ(config.learner_steps_per_env_step, 0.5);
  for (const double bad : {0.0, -1.0}) {
    config.learner_steps_per_env_step = bad;
    EXPECT_THROW(config.validate(), std::invalid_argument) << bad;
  }
}

TEST(Agent, EvaluationEpisodesUseTheMeanAndChangeNothing) {
  const AgentConfig config = tinyConfig();  // evaluation after every 2 training episodes
  Agent agent(config, toyMirror());
  ToyEnv env(25);
  runEpisodes(agent, env, 2);
  EXPECT_TRUE(agent.evaluating());
  const std::int64_t replay = agent.replaySize(), updates = agent.gradientSteps(), steps = agent.environmentSteps();
  ASSERT_GT(updates, 0);
  double eval_return = 0;
  runEpisodes(agent, env, 1, [&](const StepInfo& info, const Eigen::VectorXf& action) {
    if (!info.first) eval_return += info.reward;
    EXPECT_EQ(agent.replaySize(), replay);
    EXPECT_EQ(agent.gradientSteps(), updates);
    EXPECT_EQ(agent.environmentSteps(), steps);
    EXPECT_TRUE(action.allFinite());
  });
  EXPECT_EQ(agent.evaluationEpisodes(), 1);
  EXPECT_EQ(agent.evaluationSteps(), 25);
  EXPECT_FALSE(agent.evaluating());
  const std::vector<StatisticsRow> rows = popAll(agent);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_FALSE(rows[1].evaluation);
  EXPECT_TRUE(rows[2].evaluation);
  EXPECT_TRUE(std::isnan(rows[2].episode_return));
  EXPECT_NEAR(rows[2].evaluation_return, eval_return, 1e-9);
  EXPECT_TRUE(std::isnan(rows[2].critic_loss));  // no learning in it
  EXPECT_TRUE(std::isfinite(rows[2].policy_mirror_error));
  EXPECT_GT(rows[2].policy_mirror_error, 0.0);
  EXPECT_EQ(rows[2].episode, 3);
  EXPECT_EQ(rows[2].environment_steps, steps);
}

TEST(Agent, EvaluationsComeInBlocksOfTheConfiguredLength) {
  AgentConfig config = tinyConfig();
  config.evaluation_interval = 2;
  config.evaluation_episodes = 3;
  Agent agent(config);
  ToyEnv env(6);
  runEpisodes(agent, env, 10);
  std::string kinds;
  for (const StatisticsRow& row : popAll(agent)) kinds += row.evaluation ? 'E' : 'T';
  EXPECT_EQ(kinds, "TTEEETTEEE");
  EXPECT_EQ(agent.evaluationEpisodes(), 6);
  config.evaluation_episodes = 0;
  EXPECT_THROW(config.validate(), std::invalid_argument);
}

TEST(Agent, EvaluationsStartFromAFixedSetOfSeedsAndTrainingFollowsTheSimSequence) {
  AgentConfig config = tinyConfig();
  config.evaluation_interval = 2;
  config.evaluation_episodes = 2;
  Agent agent(config);
  ToyEnv env(4);
  std::vector<std::uint64_t> seeds;
  std::string kinds;
  for (int e = 0; e < 8; ++e) {
    seeds.push_back(agent.nextEpisodeSeed());
    kinds += agent.evaluating() ? 'E' : 'T';
    runEpisodes(agent, env, 1);
  }
  ASSERT_EQ(kinds, "TTEETTEE");
  // Training episodes: the sim node's sequence, episode id = episodes so far.
  for (int e : {0, 1, 4, 5}) EXPECT_EQ(seeds[e], quadruped_common::episodeSeed(config.mpo.seed, e)) << e;
  // Evaluation blocks: the same two start seeds each time, distinct from each other and from training.
  EXPECT_EQ(seeds[2], seeds[6]);
  EXPECT_EQ(seeds[3], seeds[7]);
  EXPECT_NE(seeds[2], seeds[3]);
  for (int e : {0, 1, 4, 5}) EXPECT_NE(seeds[e], seeds[2]);
  EXPECT_EQ(seeds[2], Agent::evaluationSeed(0));
  EXPECT_EQ(seeds[3], Agent::evaluationSeed(1));
}

TEST(Agent, EveryRunEvaluatesFromTheSameStartStatesWhateverItsSeedOrCondition) {
  // Two runs of other seeds, one of them augmented: their evaluation blocks reset with the same
  // seeds (the fixed set), their training episodes with their own.
  auto seedsOf = [](std::uint64_t seed, bool augmented) {
    AgentConfig config = tinyConfig();
    config.mpo.seed = seed;
    config.mpo.condition = augmented ? Condition::kAugmented : Condition::kNormal;
    config.evaluation_interval = 1;
    config.evaluation_episodes = 3;
    Agent agent(config, toyMirror());
    ToyEnv env(3);
    std::vector<std::uint64_t> training, evaluation;
    for (int e = 0; e < 8; ++e) {
      (agent.evaluating() ? evaluation : training).push_back(agent.nextEpisodeSeed());
      runEpisodes(agent, env, 1);
    }
    return std::make_pair(training, evaluation);
  };
  const auto a = seedsOf(7, false), b = seedsOf(1234, true);
  EXPECT_EQ(a.second, b.second);
  ASSERT_EQ(a.second.size(), 6u);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(a.second[j], Agent::evaluationSeed(j));
  EXPECT_NE(a.first, b.first);
}

TEST(Agent, AnEvaluationBlockReportsItsMeanReturnRightingRateAndUprightReturn) {
  // ToyEnv's entry 3 (the stand-in for torso_upright) is 0.05 * episode id and never changes:
  // starts below 0.5 are back starts that stay there, the others upright starts.
  AgentConfig config = tinyConfig();
  config.evaluation_interval = 7;
  config.evaluation_episodes = 3;
  Agent agent(config);
  ToyEnv env(5);
  auto block = [&](std::vector<double>* returns) {
    runEpisodes(agent, env, 7);
    popAll(agent);
    for (int j = 0; j < 3; ++j) {
      double sum = 0;
      runEpisodes(agent, env, 1, [&](const StepInfo& info, const Eigen::VectorXf&) {
        if (!info.first) sum += info.reward;
      });
      returns->push_back(sum);
    }
    return popAll(agent);
  };
  // Episode ids 7, 8, 9: uprights 0.35, 0.4, 0.45, three back starts, none righted.
  std::vector<double> returns;
  std::vector<StatisticsRow> rows = block(&returns);
  ASSERT_EQ(rows.size(), 3u);
  for (int j = 0; j < 3; ++j) {
    EXPECT_TRUE(rows[j].evaluation);
    EXPECT_NEAR(rows[j].start_upright, 0.05 * (7 + j), 1e-6);
    EXPECT_NEAR(rows[j].end_upright, 0.05 * (7 + j), 1e-6);
  }
  EXPECT_TRUE(std::isnan(rows[0].evaluation_mean_return));  // only the block's last row has them
  EXPECT_TRUE(std::isnan(rows[1].righting_rate));
  EXPECT_NEAR(rows[2].evaluation_mean_return, (returns[0] + returns[1] + returns[2]) / 3, 1e-9);
  EXPECT_EQ(rows[2].righting_rate, 0.0);
  EXPECT_TRUE(std::isnan(rows[2].upright_return));  // no upright start
  // Episode ids 17, 18, 19: uprights 0.85, 0.9, 0.95, three upright starts.
  returns.clear();
  rows = block(&returns);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_NEAR(rows[2].upright_return, (returns[0] + returns[1] + returns[2]) / 3, 1e-9);
  EXPECT_NEAR(rows[2].upright_return, rows[2].evaluation_mean_return, 1e-9);
  EXPECT_TRUE(std::isnan(rows[2].righting_rate));  // no back start
}

TEST(EvaluationBlock, CountsBackStartsThatEndUprightAndAveragesTheUprightStarts) {
  EvaluationBlock block;
  block.add(10.0, -0.9, -0.95);  // back start, stays on its back
  block.add(800.0, 0.2, 0.97);   // back start (below 0.5), righted
  block.add(900.0, 0.8, 0.99);   // upright start
  block.add(300.0, 0.6, 0.1);    // upright start that fell over
  StatisticsRow row;
  block.take(&row);
  EXPECT_DOUBLE_EQ(row.evaluation_mean_return, 2010.0 / 4);
  EXPECT_DOUBLE_EQ(row.righting_rate, 0.5);
  EXPECT_DOUBLE_EQ(row.upright_return, 600.0);
  EXPECT_EQ(block.episodes(), 0);  // take() starts over
}

TEST(EvaluationBlock, SetStateRefusesCountsThatAreNotCounts) {
  EvaluationBlock block;
  block.add(5.0, -1.0, -1.0);
  const std::vector<double> good = block.state();
  const double nan = std::nan("");
  for (const std::vector<double>& bad :
       {std::vector<double>{nan, 1, 0, 0, 5, 0}, std::vector<double>{1.5, 1, 0, 0, 5, 0},
        std::vector<double>{-1, 0, 0, 0, 5, 0}, std::vector<double>{1, 1, 2, 0, 5, 0},
        std::vector<double>{1, 1, 0, 0, nan, 0}, std::vector<double>{1e300, 1, 0, 0, 5, 0},
        std::vector<double>{1, 1, 0}}) {
    EXPECT_THROW(block.setState(bad), std::invalid_argument);
    EXPECT_EQ(block.state(), good);  // nothing changed
  }
}

TEST(AgentConfig, ARatioSoLargeItsUpdateCountCouldOverflowIsRefusedByName) {
  AgentConfig config = tinyConfig();
  config.learner_steps_per_env_step = 1e300;
  try {
    config.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("learner_steps_per_env_step"), std::string::npos) << e.what();
  }
  config.learner_steps_per_env_step = 0.5;
  config.exploration_correlation = 1.0f;
  EXPECT_THROW(config.validate(), std::invalid_argument);  // white to almost constant: [0, 1)
}

TEST(StatisticsAccumulator, SetStateRefusesANonFiniteCountBeforeConvertingIt) {
  // The fuzzer's finding a52bdd60: a NaN count reached a float-to-integer conversion (UB).
  StatisticsAccumulator accumulator;
  std::vector<double> state = accumulator.state();
  for (double bad : {std::nan(""), -1.0, 2.5, 1e300, std::numeric_limits<double>::infinity()}) {
    state[0] = bad;
    EXPECT_THROW(accumulator.setState(state), std::invalid_argument) << bad;
  }
  EXPECT_EQ(accumulator.count(), 0);
}

// policy_stddev is the mean of the updates' mean_policy_stddev; a state without its sum (an agent
// checkpoint written before the column) loads, and only that column of the next row is NaN.
TEST(StatisticsAccumulator, PolicyStddevIsAveragedAndAShorterStateLoads) {
  StatisticsAccumulator accumulator;
  MpoStatistics stats;
  stats.critic_loss = 2.0f;
  stats.mean_policy_stddev = 0.5f;
  accumulator.add(stats);
  stats.mean_policy_stddev = 0.7f;
  accumulator.add(stats);
  std::vector<double> state = accumulator.state();
  StatisticsRow row;
  accumulator.take(&row);
  EXPECT_NEAR(row.policy_stddev, 0.6, 1e-7);
  EXPECT_DOUBLE_EQ(row.critic_loss, 2.0);

  state.pop_back();
  accumulator.setState(state);
  EXPECT_EQ(accumulator.count(), 2);
  accumulator.take(&row);
  EXPECT_TRUE(std::isnan(row.policy_stddev));
  EXPECT_DOUBLE_EQ(row.critic_loss, 2.0);
  state.pop_back();
  EXPECT_THROW(accumulator.setState(state), std::invalid_argument);
}

TEST(Agent, EvaluationActionsAreThePolicyMeanAndTrainingActionsAreSamples) {
  AgentConfig config = tinyConfig();
  config.evaluation_interval = 1;
  Agent agent(config);
  ToyEnv env(5);
  std::vector<double> obs = env.reset(0);
  // Training episode: two first steps at the same observation give different samples.
  const Eigen::VectorXf a1 = agent.observe(obs.data(), kObs, firstStep());
  const Eigen::VectorXf a2 = agent.observe(obs.data(), kObs, firstStep());
  EXPECT_GT((a1 - a2).norm(), 1e-4f);
  EXPECT_EQ(agent.interruptedEpisodes(), 1);
  StepInfo info;
  Eigen::VectorXf action = a2;
  while (!info.last) {
    const std::vector<double> next = env.step(action, &info);
    action = agent.observe(next.data(), kObs, info);
  }
  EXPECT_TRUE(agent.evaluating());
  // Evaluation episode: the mean, the same twice; the learner's own mean agrees.
  const Eigen::VectorXf e1 = agent.observe(obs.data(), kObs, firstStep());
  EXPECT_TRUE(agent.evaluating());
  const Eigen::VectorXf e2 = agent.observe(obs.data(), kObs, firstStep());
  EXPECT_EQ(e1, e2);
  GaussianPolicy<float>::Workspace ws;
  const Eigen::VectorXf obs_f = Eigen::Map<const Eigen::VectorXd>(obs.data(), kObs).cast<float>();
  agent.learner().policy().forward(ws, obs_f);
  EXPECT_TRUE(e1.isApprox(ws.mean.col(0)));
}

TEST(Agent, AnInterruptedEpisodeIsFlushedAndGivesNoRow) {
  AgentConfig config = tinyConfig();
  config.mpo.min_replay_size = 1000;
  Agent agent(config);
  ToyEnv env(50);
  std::vector<double> obs = env.reset(0);
  Eigen::VectorXf action = agent.observe(obs.data(), kObs, firstStep());
  StepInfo info;
  for (int i = 0; i < 7; ++i) {
    obs = env.step(action, &info);
    action = agent.observe(obs.data(), kObs, info);
  }
  EXPECT_EQ(agent.replaySize(), 7 - (config.mpo.n_step - 1));
  obs = env.reset(1);
  agent.observe(obs.data(), kObs, firstStep());
  EXPECT_EQ(agent.replaySize(), 7);  // the pending steps became shorter transitions
  EXPECT_EQ(agent.interruptedEpisodes(), 1);
  EXPECT_EQ(agent.episodes(), 0);
  StatisticsRow row;
  EXPECT_FALSE(agent.popRow(&row));
}

TEST(Agent, TheSameSeedGivesTheSameRowsAndAnotherSeedOthers) {
  auto run = [](std::uint64_t seed, bool augmented) {
    AgentConfig config = tinyConfig();
    config.mpo.seed = seed;
    config.mpo.condition = augmented ? Condition::kAugmented : Condition::kNormal;
    Agent agent(config, toyMirror());
    ToyEnv env(20);
    runEpisodes(agent, env, 5);
    return popAll(agent);
  };
  const std::vector<StatisticsRow> a = run(3, true), b = run(3, true), c = run(4, true);
  expectSameRows(a, b);
  ASSERT_EQ(a.size(), c.size());
  EXPECT_NE(a.back().critic_loss, c.back().critic_loss);
  // The augmented learner differs from the normal one on the same data stream's seed.
  const std::vector<StatisticsRow> n = run(3, false);
  EXPECT_NE(a.back().critic_loss, n.back().critic_loss);
}

// With observation_normalization too: the replay's running moments travel with it, so the
// resumed agent normalises exactly as the original.
TEST(Agent, ACheckpointContinuesExactly) {
  for (bool normalise : {false, true}) {
    SCOPED_TRACE(normalise ? "observation_normalization" : "default");
    AgentConfig config = tinyConfig();
    config.mpo.observation_normalization = normalise;
    if (normalise) config.mpo.replay_size = 50;  // evictions before the save: the moments' removals
    const std::string path = scratchPath("continue.bin");
    ToyEnv env(20);
    // The original runs 4 episodes, saves, runs 4 more.
    Agent original(config, toyMirror());
    runEpisodes(original, env, 4);
    popAll(original);
    original.save(path);
    std::vector<Eigen::VectorXf> actions_original;
    runEpisodes(original, env, 4,
                [&](const StepInfo&, const Eigen::VectorXf& a) { actions_original.push_back(a); });
    const std::vector<StatisticsRow> rows_original = popAll(original);

    // A fresh agent loads the checkpoint and runs the same 4 episodes.
    Agent resumed(config, toyMirror());
    resumed.load(path);
    EXPECT_EQ(resumed.episodes(), 4);
    std::vector<Eigen::VectorXf> actions_resumed;
    runEpisodes(resumed, env, 4, [&](const StepInfo&, const Eigen::VectorXf& a) { actions_resumed.push_back(a); });
    expectSameRows(rows_original, popAll(resumed));
    ASSERT_EQ(actions_original.size(), actions_resumed.size());
    for (size_t i = 0; i < actions_original.size(); ++i) EXPECT_EQ(actions_original[i], actions_resumed[i]) << i;
    EXPECT_EQ(resumed.replaySize(), original.replaySize());
    EXPECT_EQ(resumed.gradientSteps(), original.gradientSteps());
    std::remove(path.c_str());
  }
}

TEST(Agent, ACheckpointInsideAnEvaluationBlockKeepsTheBlocksStatistics) {
  AgentConfig config = tinyConfig();
  config.evaluation_interval = 2;
  config.evaluation_episodes = 3;
  const std::string path = scratchPath("mid_block.bin");
  ToyEnv env(10);
  // Two training episodes and one of the block's three evaluation episodes, then the save.
  Agent original(config, toyMirror());
  runEpisodes(original, env, 3);
  popAll(original);
  original.save(path);
  runEpisodes(original, env, 2);
  const std::vector<StatisticsRow> rows_original = popAll(original);
  ASSERT_EQ(rows_original.size(), 2u);
  ASSERT_FALSE(std::isnan(rows_original[1].evaluation_mean_return));

  Agent resumed(config, toyMirror());
  resumed.load(path);
  runEpisodes(resumed, env, 2);
  expectSameRows(rows_original, popAll(resumed));
  std::remove(path.c_str());
}

TEST(Agent, CheckpointsAreRefusedMidEpisodeAndWhenBadAndLeaveTheAgentAsItWas) {
  const AgentConfig config = tinyConfig();
  const std::string path = scratchPath("bad.bin");
  ToyEnv env(20);
  Agent agent(config);
  runEpisodes(agent, env, 2);
  agent.save(path);

  // Mid-episode: refused.
  std::vector<double> obs = env.reset(9);
  agent.observe(obs.data(), kObs, firstStep());
  EXPECT_THROW(agent.save(path), std::logic_error);

  // A corrupt copy: one byte flipped in the middle.
  std::string bytes = quadruped_common::readWholeFile(path);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x5a);
  const std::string corrupt = scratchPath("corrupt.bin");
  quadruped_common::writeFileAtomically(corrupt, bytes);
  Agent other(config);
  runEpisodes(other, env, 1);
  const std::int64_t steps = other.environmentSteps(), replay = other.replaySize();
  EXPECT_THROW(other.load(corrupt), std::runtime_error);
  EXPECT_THROW(other.load(scratchPath("missing.bin")), std::runtime_error);
  quadruped_common::writeFileAtomically(corrupt, bytes.substr(0, 30));
  EXPECT_THROW(other.load(corrupt), std::runtime_error);
  EXPECT_EQ(other.environmentSteps(), steps);
  EXPECT_EQ(other.replaySize(), replay);

  // Another config: refused, naming the field.
  AgentConfig changed = config;
  changed.mpo.batch_size = 32;
  Agent third(changed);
  try {
    third.load(path);
    ADD_FAILURE() << "a checkpoint of another config loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("batch_size"), std::string::npos) << e.what();
  }
  EXPECT_EQ(third.environmentSteps(), 0);
  std::remove(path.c_str());
  std::remove(corrupt.c_str());
}

TEST(Agent, ASaveOnAFullDiskFailsClearlyAndKeepsThePreviousCheckpoint) {
  const AgentConfig config = tinyConfig();
  const std::string path = scratchPath("full_disk.bin");
  ToyEnv env(20);
  Agent agent(config);
  runEpisodes(agent, env, 2);
  agent.save(path);
  const std::string previous = quadruped_common::readWholeFile(path);
  runEpisodes(agent, env, 2);
  {
    // Room for less than half a checkpoint.
    quadruped_common::FileSizeLimit full_disk(previous.size() / 2);
    try {
      agent.save(path);
      ADD_FAILURE() << "the save went through a full disk";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  // The previous checkpoint is whole and loads; the agent itself goes on and saves later.
  EXPECT_EQ(quadruped_common::readWholeFile(path), previous);
  Agent resumed(config);
  resumed.load(path);
  EXPECT_EQ(resumed.episodes(), 2);
  EXPECT_EQ(agent.episodes(), 4);
  agent.save(path);
  Agent later(config);
  later.load(path);
  EXPECT_EQ(later.episodes(), 4);
  std::remove(path.c_str());
}

TEST(Agent, AnEpisodeInterruptedForAShutdownKeepsItsStepsAndCanBeSaved) {
  const AgentConfig config = tinyConfig();
  ToyEnv env(20);
  Agent agent(config);
  runEpisodes(agent, env, 1);
  // Half an episode, then the sims are gone: the agent must be able to save anyway.
  std::vector<double> obs = env.reset(1);
  Eigen::VectorXf action = agent.observe(obs.data(), kObs, firstStep());
  StepInfo info;
  for (int t = 0; t < 7; ++t) {
    obs = env.step(action, &info);
    action = agent.observe(obs.data(), kObs, info);
  }
  ASSERT_FALSE(agent.betweenEpisodes());
  agent.interruptEpisode();
  EXPECT_TRUE(agent.betweenEpisodes());
  EXPECT_EQ(agent.interruptedEpisodes(), 1);
  EXPECT_EQ(agent.episodes(), 1);  // an interruption is no finished episode
  EXPECT_EQ(agent.environmentSteps(), 27);
  EXPECT_EQ(agent.replaySize(), 27);  // the 7 steps flushed as truncated transitions
  agent.interruptEpisode();           // between episodes: nothing happens
  EXPECT_EQ(agent.interruptedEpisodes(), 1);
  const std::string path = scratchPath("interrupted.bin");
  agent.save(path);
  Agent resumed(config);
  resumed.load(path);
  EXPECT_EQ(resumed.replaySize(), 27);
  EXPECT_EQ(resumed.interruptedEpisodes(), 1);
  std::remove(path.c_str());
}

TEST(Agent, TwoActorsRunEpisodesAtOnceWithoutMixingTheirTransitions) {
  // n = 1: each stored transition is one actor's (s, a, s') of one step.
  AgentConfig config = tinyConfig();
  config.mpo.n_step = 1;
  config.evaluation_interval = 2;
  Agent agent(config);
  ToyEnv envs[2] = {ToyEnv(10), ToyEnv(7)};  // different lengths: their episodes overlap out of phase
  std::vector<double> obs[2];
  Eigen::VectorXf action[2];
  StepInfo info[2];
  bool evaluating[2] = {false, false};
  std::vector<std::pair<Eigen::VectorXf, Eigen::VectorXf>> expected;  // (s, s') of training steps
  int episodes_started[2] = {0, 0};
  const auto start = [&](int k) {
    obs[k] = envs[k].reset(10 * k + episodes_started[k]++);
    info[k] = firstStep();
    action[k] = agent.observe(k, std::vector<float>(obs[k].begin(), obs[k].end()).data(), kObs, info[k]);
  };
  start(0);
  start(1);
  evaluating[0] = agent.evaluating();
  int finished = 0;
  while (finished < 12) {
    for (int k = 0; k < 2; ++k) {
      const std::vector<double> before = obs[k];
      obs[k] = envs[k].step(action[k], &info[k]);
      const std::vector<float> now(obs[k].begin(), obs[k].end());
      action[k] = agent.observe(k, now.data(), kObs, info[k]);
      if (!(k == 0 && evaluating[0])) {
        expected.emplace_back(Eigen::Map<const Eigen::VectorXd>(before.data(), kObs).cast<float>(),
                              Eigen::Map<const Eigen::VectorXf>(now.data(), kObs));
      }
      if (info[k].last) {
        ++finished;
        // The save waits for every actor to be between episodes.
        if (k == 0) EXPECT_THROW(agent.save(scratchPath("two_actors.bin")), std::logic_error);
        start(k);
        if (k == 0) evaluating[0] = agent.evaluating();
      }
    }
  }
  // Every stored transition is one actor's own step, and every training step is stored once.
  ASSERT_EQ(agent.replaySize(), static_cast<std::int64_t>(expected.size()));
  for (std::int64_t i = 0; i < agent.replaySize(); ++i) {
    const Transition t = agent.replay().at(i);
    bool found = false;
    for (const auto& [s0, s1] : expected) found = found || (t.observation == s0 && t.next_observation == s1);
    EXPECT_TRUE(found) << "transition " << i << " joins two actors' steps";
  }
  EXPECT_GT(agent.evaluationEpisodes(), 0);  // actor 0 evaluated ...
  EXPECT_EQ(agent.interruptedEpisodes(), 0);
  const std::vector<float> any(kObs, 0.0f);
  EXPECT_THROW(agent.observe(Agent::kMaxActors, any.data(), kObs, firstStep()), std::invalid_argument);
  // ... and a shutdown cuts both running episodes, then saves.
  agent.interruptEpisode();
  EXPECT_EQ(agent.interruptedEpisodes(), 2);
  EXPECT_TRUE(agent.betweenEpisodes());
  agent.save(scratchPath("two_actors.bin"));
  std::remove(scratchPath("two_actors.bin").c_str());
}

TEST(Agent, ATakenActionReplacesTheChosenOneInTheStoredTransition) {
  // n = 1 so that a transition is (s, a, r, s') of one step.
  AgentConfig config = tinyConfig();
  config.mpo.n_step = 1;
  config.evaluation_interval = 0;
  Agent agent(config);
  ToyEnv env(3);
  std::vector<double> obs = env.reset(0);
  Eigen::VectorXf chosen = agent.observe(obs.data(), kObs, firstStep());
  const Eigen::Vector2f taken(0.25f, -0.75f);
  ASSERT_NE(chosen, Eigen::VectorXf(taken));
  agent.setTakenAction(taken.data(), kAct);
  // Bad ones change nothing.
  const Eigen::Vector3f too_long(0.f, 0.f, 0.f);
  EXPECT_THROW(agent.setTakenAction(too_long.data(), 3), std::invalid_argument);
  const Eigen::Vector2f nan(std::nanf(""), 0.f);
  EXPECT_THROW(agent.setTakenAction(nan.data(), kAct), std::invalid_argument);
  StepInfo info;
  obs = env.step(taken, &info);
  agent.observe(obs.data(), kObs, info);
  ASSERT_EQ(agent.replay().size(), 1);
  EXPECT_EQ(agent.replay().at(0).action, Eigen::VectorXf(taken));
  // Not after a last step: no transition would store it.
  while (!info.last) {
    obs = env.step(taken, &info);
    agent.observe(obs.data(), kObs, info);
  }
  EXPECT_THROW(agent.setTakenAction(taken.data(), kAct), std::logic_error);
}

TEST(Agent, AStepReachedByAForeignActionStoresNoTransitionAndIsCounted) {
  // An episode of 10 steps whose steps 4 and 5 were reached by another action than the agent's
  // (a command by hand): every stored action is one that was applied after its observation, and
  // no transition spans the foreign steps.
  AgentConfig config = tinyConfig();
  config.mpo.n_step = 3;
  config.mpo.min_replay_size = 1000;
  config.evaluation_interval = 0;
  Agent agent(config);
  ToyEnv env(10);
  const Eigen::Vector2f command(0.125f, -0.375f);
  std::vector<std::vector<double>> observations{env.reset(0)};
  std::vector<Eigen::VectorXf> applied;  // applied[t]: the action taken at observations[t]
  Eigen::VectorXf action = agent.observe(observations[0].data(), kObs, firstStep());
  StepInfo info;
  for (int t = 0; !info.last; ++t) {
    const bool foreign = t == 3 || t == 4;
    applied.push_back(foreign ? Eigen::VectorXf(command) : action);
    observations.push_back(env.step(applied.back(), &info));
    info.foreign_action = foreign;
    action = agent.observe(observations.back().data(), kObs, info);
  }
  info.foreign_action = false;
  // 10 steps: 8 transitions (steps 4 and 5 store none), 2 foreign steps, one finished episode.
  EXPECT_EQ(agent.environmentSteps(), 8);
  EXPECT_EQ(agent.foreignSteps(), 2);
  EXPECT_EQ(agent.episodes(), 1);
  EXPECT_EQ(agent.interruptedEpisodes(), 0);
  ASSERT_EQ(agent.replaySize(), 8);
  for (std::int64_t i = 0; i < agent.replaySize(); ++i) {
    const Transition tr = agent.replay().at(i);
    int t = -1;
    for (int k = 0; k < static_cast<int>(observations.size()); ++k) {
      if (Eigen::VectorXf(Eigen::Map<const Eigen::VectorXd>(observations[k].data(), kObs).cast<float>()) ==
          tr.observation) {
        t = k;
      }
    }
    ASSERT_GE(t, 0) << "transition " << i << " starts at no observation of the episode";
    EXPECT_NE(t, 3) << "a transition starts at a step left by a foreign action";
    EXPECT_NE(t, 4) << "a transition starts at a step left by a foreign action";
    EXPECT_EQ(tr.action, applied[static_cast<std::size_t>(t)]) << "transition " << i << " from step " << t;
    // The chain before the foreign steps ends at step 3 (bootstrapping from it), not beyond.
    const int end = t < 3 ? 3 : 10;
    const int n = std::min(config.mpo.n_step, end - t);
    EXPECT_EQ(tr.next_observation,
              Eigen::VectorXf(Eigen::Map<const Eigen::VectorXd>(observations[t + n].data(), kObs).cast<float>()))
        << "transition " << i << " from step " << t;
  }
  // The row, the progress line and a checkpoint carry the count.
  StatisticsRow row;
  ASSERT_TRUE(agent.popRow(&row));
  EXPECT_EQ(row.foreign_steps, 2);
  EXPECT_EQ(row.episode_steps, 10);
  EXPECT_NE(TrainingRun::progressLine(row, 0.0, 0.0).find("foreign_steps 2"), std::string::npos);
  const std::string path = scratchPath("foreign.bin");
  agent.save(path);
  Agent loaded(config);
  loaded.load(path);
  EXPECT_EQ(loaded.foreignSteps(), 2);
  EXPECT_EQ(loaded.environmentSteps(), 8);
  std::remove(path.c_str());
  // The flag means nothing on a first step.
  std::vector<double> obs = env.reset(1);
  StepInfo first = firstStep();
  first.foreign_action = true;
  agent.observe(obs.data(), kObs, first);
  EXPECT_EQ(agent.foreignSteps(), 2);
}

TEST(Agent, AForgedCheckpointWithAValidCrcIsRefused) {
  const AgentConfig config = tinyConfig();
  const std::string path = scratchPath("honest.bin");
  ToyEnv env(20);
  Agent agent(config);
  runEpisodes(agent, env, 3);
  agent.save(path);
  const std::string honest = quadruped_common::readWholeFile(path);
  // The counters follow the 16-byte header and the length-prefixed config fingerprint.
  std::uint64_t fingerprint_length = 0;
  std::memcpy(&fingerprint_length, honest.data() + 16, sizeof(fingerprint_length));
  const std::size_t counters = 16 + sizeof(std::uint64_t) + fingerprint_length;
  const auto forge = [&](int counter, std::int64_t value) {
    std::string bytes = honest;
    std::memcpy(&bytes[counters + 8 * counter], &value, sizeof(value));
    const std::size_t body = bytes.size() - sizeof(std::uint32_t);
    const std::uint32_t crc = quadruped_common::crc32(bytes.data(), body);
    std::memcpy(&bytes[body], &crc, sizeof(crc));
    const std::string forged = scratchPath("forged.bin");
    quadruped_common::writeFileAtomically(forged, bytes);
    return forged;
  };
  // Sanity: rewriting a counter with its own value gives a file that loads.
  std::int64_t episodes = 0;
  std::memcpy(&episodes, honest.data() + counters + 8 * 2, sizeof(episodes));
  ASSERT_EQ(episodes, 3);
  Agent same(config);
  same.load(forge(2, episodes));
  EXPECT_EQ(same.episodes(), 3);
  // Counters 8 and 9 (ready steps, lockstep updates run): a trillion ready steps would make the
  // next step run ~2.5e11 updates; updates "not yet run" as many.
  Agent target(config);
  for (const auto& [counter, value] : std::vector<std::pair<int, std::int64_t>>{
           {8, 1000000000000}, {9, 0}, {0, 1000000000000}, {2, -1}, {2, 4}}) {
    try {
      target.load(forge(counter, value));
      ADD_FAILURE() << "counter " << counter << " = " << value << " loaded";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("forged.bin"), std::string::npos) << e.what();
    }
    EXPECT_EQ(target.episodes(), 0) << "a refused load changed the agent";
  }
  std::remove(path.c_str());
  std::remove(scratchPath("forged.bin").c_str());
}

TEST(Agent, BadStepsAreRefusedWithoutChange) {
  Agent agent(tinyConfig());
  std::vector<double> obs(kObs, 0.1);
  StepInfo step;
  EXPECT_THROW(agent.observe(obs.data(), kObs, step), std::logic_error);  // no episode yet
  EXPECT_THROW(agent.observe(obs.data(), kObs - 1, firstStep()), std::invalid_argument);
  obs[2] = std::nan("");
  EXPECT_THROW(agent.observe(obs.data(), kObs, firstStep()), std::invalid_argument);
  obs[2] = 0.1;
  agent.observe(obs.data(), kObs, firstStep());
  step.truncated = true;  // truncated without last
  EXPECT_THROW(agent.observe(obs.data(), kObs, step), std::invalid_argument);
  step = StepInfo();
  step.discount = 0;  // a termination that does not end the episode
  EXPECT_THROW(agent.observe(obs.data(), kObs, step), std::invalid_argument);
  step = StepInfo();
  step.reward = std::nan("");
  EXPECT_THROW(agent.observe(obs.data(), kObs, step), std::invalid_argument);
  EXPECT_EQ(agent.environmentSteps(), 0);
  EXPECT_EQ(agent.replaySize(), 0);
  // float observations work as double ones do.
  const std::vector<float> obs_f(kObs, 0.1f);
  agent.observe(obs_f.data(), kObs, StepInfo());
  EXPECT_EQ(agent.environmentSteps(), 1);
}

TEST(Agent, FreeRunningLearnerStepsOnlyOnDemand) {
  AgentConfig config = tinyConfig();
  config.schedule = LearnerSchedule::kFreeRunning;
  config.evaluation_interval = 0;
  Agent agent(config);
  EXPECT_FALSE(agent.learnerStep());  // empty replay
  ToyEnv env(30);
  runEpisodes(agent, env, 2);
  EXPECT_EQ(agent.gradientSteps(), 0);  // observe() never updates in this schedule
  EXPECT_GE(agent.replaySize(), config.mpo.min_replay_size);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(agent.learnerStep());
  EXPECT_EQ(agent.gradientSteps(), 3);
  const StatisticsRow current = agent.currentStatistics();
  EXPECT_EQ(current.gradient_step, 3);
  EXPECT_TRUE(std::isfinite(current.critic_loss));
  EXPECT_EQ(parseLearnerSchedule("free"), LearnerSchedule::kFreeRunning);

  // A learner thread beside the acting thread: every update it reports is counted, the acting
  // side's episodes and inserts are all there, and a checkpoint between episodes loads.
  std::atomic<bool> stop{false};
  std::atomic<int> updates{0};
  std::thread learner([&] {
    while (!stop) updates += agent.learnerStep() ? 1 : 0;
  });
  int episodes = 2;
  while (updates < 5 && episodes < 100000) {
    runEpisodes(agent, env, 1);
    ++episodes;
  }
  const std::string path = scratchPath("free.bin");
  agent.save(path);
  stop = true;
  learner.join();
  EXPECT_GE(updates.load(), 5);
  EXPECT_EQ(agent.gradientSteps(), 3 + updates.load());
  EXPECT_EQ(agent.trainingEpisodes(), episodes);
  EXPECT_EQ(agent.environmentSteps(), episodes * 30);
  EXPECT_EQ(agent.replaySize(), std::min(episodes * 30, config.mpo.replay_size));
  Agent loaded(config);
  loaded.load(path);
  EXPECT_EQ(loaded.environmentSteps(), episodes * 30);
  std::remove(path.c_str());
  EXPECT_THROW(parseLearnerSchedule("fast"), std::invalid_argument);
}

}  // namespace
}  // namespace quadruped_mpo
