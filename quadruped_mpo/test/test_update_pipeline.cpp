// The pipelined schedule: its worker (UpdatePipeline) runs work on its own thread and hands back
// its end and its failures; an agent on it runs exactly lockstep's gradient steps on the same
// transitions (only when they are published differs), gives the same rows whatever the thread
// count, and continues exactly from a checkpoint.
#include <gtest/gtest.h>

#include <unistd.h>

#include <Eigen/Core>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "quadruped_mpo/agent/agent.h"
#include "quadruped_mpo/agent/update_pipeline.h"
#include "quadruped_mpo/experiment/experiment_arguments.h"
#include "toy_agent_env.h"

namespace quadruped_mpo {
namespace {

using testing::firstStep;
using testing::kAct;
using testing::kObs;
using testing::runEpisodes;
using testing::tinyConfig;
using testing::ToyEnv;

TEST(UpdatePipeline, RunsWorkOnItsOwnThreadAndWaitReturnsAfterIt) {
  UpdatePipeline pipeline;
  EXPECT_FALSE(pipeline.busy());
  pipeline.wait();  // nothing out: returns at once
  std::thread::id worker;
  std::atomic<bool> done{false};
  pipeline.launch([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    worker = std::this_thread::get_id();
    done = true;
  });
  EXPECT_TRUE(pipeline.busy());
  EXPECT_THROW(pipeline.launch([] {}), std::logic_error);  // one piece of work at a time
  pipeline.wait();
  EXPECT_TRUE(done);
  EXPECT_FALSE(pipeline.busy());
  EXPECT_NE(worker, std::this_thread::get_id());
  // The same thread again for the next work.
  std::thread::id second;
  pipeline.launch([&] { second = std::this_thread::get_id(); });
  pipeline.wait();
  EXPECT_EQ(second, worker);
}

TEST(UpdatePipeline, WaitRethrowsWhatTheWorkThrewAndTheWorkerGoesOn) {
  UpdatePipeline pipeline;
  pipeline.launch([] { throw std::runtime_error("update failed"); });
  try {
    pipeline.wait();
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "update failed");
  }
  int ran = 0;
  pipeline.launch([&] { ran = 1; });
  pipeline.wait();
  EXPECT_EQ(ran, 1);
}

TEST(UpdatePipeline, ItsDestructorWaitsForTheWorkStillRunning) {
  std::atomic<bool> done{false};
  {
    UpdatePipeline pipeline;
    pipeline.launch([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
      done = true;
    });
  }
  EXPECT_TRUE(done);
}

AgentConfig pipelinedConfig() {
  AgentConfig config = tinyConfig();
  config.schedule = LearnerSchedule::kPipelined;
  config.evaluation_interval = 0;
  config.learner_steps_per_env_step = 0.5;
  return config;
}

// Runs `episodes` episodes applying a fixed sequence of actions (a bag's), the same for any agent.
std::vector<StatisticsRow> runTaken(Agent& agent, ToyEnv& env, int episodes) {
  std::vector<StatisticsRow> rows;
  int t = 0;
  for (int e = 0; e < episodes; ++e) {
    std::vector<double> obs = env.reset(e);
    StepInfo info = firstStep();
    agent.observe(obs.data(), kObs, info);
    while (!info.last) {
      const Eigen::Vector2f taken(std::sin(0.7f * t), std::cos(0.3f * t));
      ++t;
      agent.setTakenAction(taken.data(), kAct);
      obs = env.step(taken, &info);
      agent.observe(obs.data(), kObs, info);
    }
    StatisticsRow row;
    while (agent.popRow(&row)) rows.push_back(row);
  }
  return rows;
}

TEST(PipelinedSchedule, RunsLockstepsGradientStepsOnTheSameTransitions) {
  for (bool normalise : {false, true}) {
    SCOPED_TRACE(normalise ? "observation_normalization" : "default");
    AgentConfig config = pipelinedConfig();
    config.mpo.observation_normalization = normalise;
    AgentConfig lockstep_config = config;
    lockstep_config.schedule = LearnerSchedule::kLockstep;
    Agent lockstep(lockstep_config);
    Agent pipelined(config);
    ToyEnv env_a(15), env_b(15);
    const std::vector<StatisticsRow> a = runTaken(lockstep, env_a, 4);
    const std::vector<StatisticsRow> b = runTaken(pipelined, env_b, 4);
    // Episode ends publish every update due: the rows agree to the bit, losses and duals included.
    ASSERT_EQ(a.size(), b.size());
    auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].gradient_step, b[i].gradient_step) << "row " << i;
      EXPECT_TRUE(same(a[i].critic_loss, b[i].critic_loss)) << "row " << i;
      EXPECT_TRUE(same(a[i].temperature, b[i].temperature)) << "row " << i;
    }
    EXPECT_FALSE(std::isnan(a.back().critic_loss));
    EXPECT_GT(pipelined.gradientSteps(), 10);
    pipelined.drainUpdates();
    EXPECT_TRUE(lockstep.learner().policyParameters() == pipelined.learner().policyParameters());
  }
}

TEST(PipelinedSchedule, TheActingPolicyIsOneRoundOfUpdatesBehind) {
  // Both agents sample from the learner's acting stream in the same order: their actions agree
  // until the first step with an update due, where lockstep acts after the update and the
  // pipelined agent before it (its copy takes the update at the next such step).
  AgentConfig config = pipelinedConfig();
  config.mpo.min_replay_size = 10;
  config.mpo.n_step = 1;
  AgentConfig lockstep_config = config;
  lockstep_config.schedule = LearnerSchedule::kLockstep;
  Agent pipelined(config), lockstep(lockstep_config);
  ToyEnv env(40);
  std::vector<double> obs = env.reset(0);
  EXPECT_EQ(pipelined.observe(obs.data(), kObs, firstStep()), lockstep.observe(obs.data(), kObs, firstStep()));
  StepInfo info;
  const Eigen::Vector2f taken(0.2f, -0.1f);
  bool launched = false;
  while (pipelined.gradientSteps() < 3) {
    pipelined.setTakenAction(taken.data(), kAct);
    lockstep.setTakenAction(taken.data(), kAct);
    obs = env.step(taken, &info);
    const Eigen::VectorXf p = pipelined.observe(obs.data(), kObs, info);
    const Eigen::VectorXf l = lockstep.observe(obs.data(), kObs, info);
    ASSERT_FALSE(info.last);
    if (!launched && lockstep.gradientSteps() == 0) {
      EXPECT_EQ(p, l) << "before any update";
    } else if (!launched) {
      launched = true;
      EXPECT_NE(p, l) << "the first step with an update due";
    }
  }
  EXPECT_TRUE(launched);
  // gradientSteps() counts published updates: one round behind lockstep's count.
  EXPECT_EQ(lockstep.gradientSteps(), pipelined.gradientSteps() + 1);
  pipelined.drainUpdates();
  EXPECT_EQ(lockstep.gradientSteps(), pipelined.gradientSteps());
}

TEST(PipelinedSchedule, TheSameSeedGivesTheSameRowsOnOneOrTwoThreads) {
  std::vector<std::vector<double>> runs;
  for (int threads : {1, 2, 1}) {
    Eigen::setNbThreads(threads);
    Agent agent(pipelinedConfig());
    ToyEnv env(20);
    std::vector<double> values;
    runEpisodes(agent, env, 5, [&](const StepInfo&, const Eigen::VectorXf& a) { values.push_back(a(0)); });
    StatisticsRow row;
    // (NaN, before the first update, as -1: the vectors compare by value.)
    while (agent.popRow(&row)) values.push_back(std::isnan(row.critic_loss) ? -1.0 : row.critic_loss);
    runs.push_back(values);
  }
  Eigen::setNbThreads(1);
  EXPECT_EQ(runs[0], runs[1]);
  EXPECT_EQ(runs[0], runs[2]);
}

TEST(PipelinedSchedule, ACheckpointContinuesExactly) {
  const std::string path = "/tmp/test_update_pipeline_" + std::to_string(::getpid()) + ".bin";
  const AgentConfig config = pipelinedConfig();
  ToyEnv env(20);
  Agent original(config);
  runEpisodes(original, env, 3);
  original.save(path);
  std::vector<Eigen::VectorXf> after_save;
  runEpisodes(original, env, 3, [&](const StepInfo&, const Eigen::VectorXf& a) { after_save.push_back(a); });
  Agent resumed(config);
  resumed.load(path);
  std::vector<Eigen::VectorXf> resumed_actions;
  runEpisodes(resumed, env, 3, [&](const StepInfo&, const Eigen::VectorXf& a) { resumed_actions.push_back(a); });
  EXPECT_EQ(after_save, resumed_actions);
  EXPECT_EQ(original.gradientSteps(), resumed.gradientSteps());
  std::remove(path.c_str());
}

TEST(PipelinedSchedule, TheScheduleIsParsedByNameAndAnUnknownOneRefused) {
  EXPECT_EQ(parseLearnerSchedule("pipelined"), LearnerSchedule::kPipelined);
  EXPECT_STREQ(toString(LearnerSchedule::kPipelined), "pipelined");
  try {
    parseLearnerSchedule("async");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'async' is unknown: expected lockstep, pipelined or free"), std::string::npos)
        << e.what();
  }
}

TEST(PipelinedSchedule, TrainMoveTakesItAndRefusesTheFreeScheduleByName) {
  const std::vector<std::string> base{"--output-dir", "/tmp/unused", "--env-steps", "1000"};
  EXPECT_EQ(parseExperimentArguments(base).config.agent.schedule, LearnerSchedule::kLockstep);
  std::vector<std::string> arguments = base;
  arguments.insert(arguments.end(), {"--schedule", "pipelined"});
  EXPECT_EQ(parseExperimentArguments(arguments).config.agent.schedule, LearnerSchedule::kPipelined);
  for (const char* bad : {"free", "fast"}) {
    arguments = base;
    arguments.insert(arguments.end(), {"--schedule", bad});
    try {
      parseExperimentArguments(arguments);
      ADD_FAILURE() << "--schedule " << bad << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--schedule"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace quadruped_mpo
