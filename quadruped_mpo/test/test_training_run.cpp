// The run shell every driver uses (training_run.h), on the agent's toy world: the files of a fresh
// run, a resumed run that continues the uninterrupted one's curve row for row, a finished run
// skipped, checkpoints at the cadence in environment steps, one done marker, one progress line,
// a failing checkpoint reported while the run goes on, bad settings refused by name; and the
// free-running schedule's learner thread.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "quadruped_common/atomic_file.h"
#include "quadruped_mpo/agent/agent_fields.h"
#include "quadruped_mpo/agent/config_file.h"
#include "quadruped_mpo/agent/learner_thread.h"
#include "quadruped_mpo/agent/training_run.h"
#include "toy_agent_env.h"

namespace quadruped_mpo {
namespace {

using testing::kObs;
using testing::ToyEnv;

constexpr int kEpisodeSteps = 10;

std::string scratch(const std::string& name) {
  const std::string dir = "/tmp/test_training_run_" + std::to_string(::getpid()) + "/" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

TrainingRunConfig runConfig(const std::string& dir, std::int64_t budget) {
  TrainingRunConfig config;
  config.output_dir = dir;
  config.environment_step_budget = budget;
  config.checkpoint_every_steps = 30;
  config.settings = {{"driver", "test"}};
  return config;
}

// Episodes until the run is over, as train_move drives it.
void drive(TrainingRun& run, Agent& agent, ToyEnv& env) {
  while (!run.finished()) {
    testing::runEpisodes(agent, env, 1);
    run.afterEpisode();
  }
}

std::map<std::string, std::string> keyValues(const std::string& path) {
  std::map<std::string, std::string> values;
  std::istringstream lines(quadruped_common::readWholeFile(path));
  for (std::string line; std::getline(lines, line);) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) values[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return values;
}

// The curve's rows without the wall-clock column.
std::vector<std::string> curveRows(const std::string& path) {
  std::vector<std::string> rows;
  std::istringstream lines(quadruped_common::readWholeFile(path));
  std::string header;
  std::getline(lines, header);
  int rate_column = 0;
  std::stringstream names(header);
  for (std::string name; std::getline(names, name, ',') && name != "gradient_steps_per_second";) ++rate_column;
  for (std::string line; std::getline(lines, line);) {
    std::stringstream fields(line);
    std::string kept, field;
    for (int i = 0; std::getline(fields, field, ','); ++i) {
      if (i != rate_column) kept += field + ",";
    }
    rows.push_back(kept);
  }
  return rows;
}

// A run's settings.yaml given back as a config file (train_move --config) is its agent's config,
// field for field.
TEST(TrainingRun, ItsSettingsFileAsAConfigFileGivesTheAgentConfig) {
  const std::string dir = scratch("settings");
  AgentConfig config = testing::tinyConfig();
  config.mpo.seed = 12345678901ULL;
  config.mpo.epsilon_mean = 3.3e-3f;
  config.mpo.init_log_temperature = 0.1f;
  config.learner_steps_per_env_step = 0.3;
  config.exploration_correlation = 0.9f;
  config.mpo.critic_layer_norm = true;
  config.mpo.observation_normalization = true;
  config.mpo.reset_period = 2000;
  config.mpo.condition = Condition::kAugmented;
  Agent agent(config, testing::toyMirror());
  TrainingRun run(runConfig(dir, 20), &agent);
  ASSERT_TRUE(run.open());
  AgentConfig read;
  applyConfigFile(dir + "/" + RunFiles::kSettings, &read);
  std::vector<std::string> expected, got;
  forEachAgentField(agent.config(), [&](const FieldInfo& info, const auto& field) {
    expected.push_back(std::string(info.name) + "=" + fieldText(field));
  });
  forEachAgentField(read, [&](const FieldInfo& info, const auto& field) {
    got.push_back(std::string(info.name) + "=" + fieldText(field));
  });
  EXPECT_EQ(got, expected);
  EXPECT_EQ(describe(read), describe(agent.config()));
}

TEST(TrainingRun, AFreshRunWritesItsFilesAndOneDoneMarker) {
  const std::string dir = scratch("fresh");
  Agent agent(testing::tinyConfig(), testing::toyMirror());
  ToyEnv env(kEpisodeSteps);
  std::vector<std::string> lines;
  TrainingRun run(runConfig(dir, 100), &agent, [&](const std::string& line) { lines.push_back(line); });
  ASSERT_TRUE(run.open());
  drive(run, agent, env);
  const RunSummary summary = run.finish("the budget was reached", {{"driver_count", "7"}});

  EXPECT_EQ(summary.environment_steps, 100);
  EXPECT_TRUE(summary.checkpoint_saved);
  for (const char* file : {RunFiles::kCurve, RunFiles::kCheckpoint, RunFiles::kSettings, RunFiles::kDone}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + file)) << file;
  }
  // One settings file: under run: the driver's entries, then the shell's and the schedule.
  for (const char* file : {"config.txt", RunFiles::kArguments}) {
    EXPECT_FALSE(std::filesystem::exists(dir + "/" + file)) << file;
  }
  const std::string settings = quadruped_common::readWholeFile(dir + "/" + RunFiles::kSettings);
  EXPECT_EQ(settings, run.settingsText());
  const RunSettings expected{{"driver", "test"},
                             {"environment_step_budget", "100"},
                             {"gradient_step_budget", "0"},
                             {"checkpoint_every_steps", "30"},
                             {"schedule", "lockstep"},
                             {"matmul_precision", "float32"}};
  EXPECT_EQ(runSettingsOf(settings, RunFiles::kSettings), expected);
  // The done marker: the common keys, then the driver's.
  const auto done = keyValues(dir + "/" + RunFiles::kDone);
  for (const char* key : {"reason", "checkpoint_saved", "gradient_steps", "environment_steps", "evaluation_steps",
                          "episodes", "interrupted_episodes", "replay_size", "mirrored_transitions", "last_episode_return",
                          "last_evaluation_return", "wall_seconds", "environment_steps_per_second",
                          "gradient_steps_per_second", "driver_count"}) {
    EXPECT_EQ(done.count(key), 1u) << key;
  }
  EXPECT_EQ(done.at("reason"), "the budget was reached");
  EXPECT_EQ(done.at("environment_steps"), "100");
  EXPECT_EQ(done.at("episodes"), std::to_string(agent.episodes()));
  EXPECT_EQ(done.at("driver_count"), "7");
  // One row per episode, of both kinds; a progress line per training episode and per block.
  EXPECT_EQ(static_cast<std::int64_t>(curveRows(dir + "/" + RunFiles::kCurve).size()), agent.episodes());
  int episode_lines = 0;
  for (const std::string& line : lines) episode_lines += line.rfind("episode ", 0) == 0;
  EXPECT_EQ(episode_lines, agent.episodes());  // evaluation blocks of one episode: a line each
  EXPECT_NE(lines.back().find("done (the budget was reached)"), std::string::npos) << lines.back();
}

TEST(TrainingRun, ResumedRunContinuesTheUninterruptedCurveRowForRow) {
  // Uninterrupted: 140 env steps.
  const std::string whole = scratch("whole");
  {
    Agent agent(testing::tinyConfig(), testing::toyMirror());
    ToyEnv env(kEpisodeSteps);
    TrainingRun run(runConfig(whole, 140), &agent);
    ASSERT_TRUE(run.open());
    drive(run, agent, env);
    run.finish("budget");
  }
  // 70, then resumed (a new agent and run, as a new process) to 140.
  const std::string parts = scratch("parts");
  for (std::int64_t budget : {70, 140}) {
    Agent agent(testing::tinyConfig(), testing::toyMirror());
    ToyEnv env(kEpisodeSteps);
    TrainingRunConfig config = runConfig(parts, budget);
    config.start = RunStart::kResume;
    TrainingRun run(config, &agent);
    ASSERT_TRUE(run.open());
    EXPECT_EQ(run.resumed(), budget == 140);
    drive(run, agent, env);
    run.finish("budget");
  }
  EXPECT_EQ(curveRows(parts + "/" + RunFiles::kCurve), curveRows(whole + "/" + RunFiles::kCurve));

  // Once done, a resume with the same budget has nothing to run; a larger one continues.
  Agent agent(testing::tinyConfig(), testing::toyMirror());
  TrainingRunConfig config = runConfig(parts, 140);
  config.start = RunStart::kResume;
  TrainingRun again(config, &agent);
  EXPECT_FALSE(again.open());
  config.environment_step_budget = 150;
  TrainingRun longer(config, &agent);
  EXPECT_TRUE(longer.open());
  EXPECT_TRUE(longer.resumed());
  EXPECT_FALSE(std::filesystem::exists(parts + "/" + RunFiles::kDone));  // no longer done
}

TEST(TrainingRun, AFreshRunIntoADirectoryThatHoldsARunIsRefusedUnlessItOverwrites) {
  const std::string dir = scratch("existing");
  {
    Agent agent(testing::tinyConfig(), testing::toyMirror());
    ToyEnv env(kEpisodeSteps);
    TrainingRun run(runConfig(dir, 20), &agent);
    ASSERT_TRUE(run.open());
    drive(run, agent, env);
    run.finish("budget");
  }
  const std::string curve = quadruped_common::readWholeFile(dir + "/" + RunFiles::kCurve);
  const std::string checkpoint = quadruped_common::readWholeFile(dir + "/" + RunFiles::kCheckpoint);
  Agent agent(testing::tinyConfig(), testing::toyMirror());
  TrainingRunConfig config = runConfig(dir, 20);
  config.start_options = "--resume or --overwrite";
  TrainingRun refused(config, &agent);
  try {
    refused.open();
    FAIL() << "a fresh run replaced the one in " << dir;
  } catch (const ExistingRun& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'" + dir + "' already holds a run (checkpoint.bin, learning_curve.csv, done)"),
              std::string::npos) << what;
    EXPECT_NE(what.find("(--resume or --overwrite)"), std::string::npos) << what;
  }
  // Nothing was changed.
  EXPECT_EQ(quadruped_common::readWholeFile(dir + "/" + RunFiles::kCurve), curve);
  EXPECT_EQ(quadruped_common::readWholeFile(dir + "/" + RunFiles::kCheckpoint), checkpoint);
  EXPECT_TRUE(std::filesystem::exists(dir + "/" + RunFiles::kDone));
  // A curve alone (a run that never checkpointed) counts as a run too.
  const std::string curve_only = scratch("curve_only");
  std::filesystem::create_directories(curve_only);
  quadruped_common::writeFileAtomically(curve_only + "/" + RunFiles::kCurve, curve);
  TrainingRun also_refused(runConfig(curve_only, 20), &agent);
  EXPECT_THROW(also_refused.open(), ExistingRun);
  // On purpose: replaced.
  config.overwrite = true;
  TrainingRun overwritten(config, &agent);
  ASSERT_TRUE(overwritten.open());
  EXPECT_FALSE(std::filesystem::exists(dir + "/" + RunFiles::kDone));
  EXPECT_FALSE(std::filesystem::exists(dir + "/" + RunFiles::kCheckpoint));
  // An empty directory is no run.
  const std::string empty = scratch("empty");
  std::filesystem::create_directories(empty);
  TrainingRun fresh(runConfig(empty, 20), &agent);
  EXPECT_TRUE(fresh.open());
}

TEST(TrainingRun, ResumeDropsTheRowsWrittenAfterTheCheckpoint) {
  const std::string dir = scratch("rows_after");
  Agent agent(testing::tinyConfig(), testing::toyMirror());
  ToyEnv env(kEpisodeSteps);
  TrainingRunConfig config = runConfig(dir, 100);
  TrainingRun run(config, &agent);
  ASSERT_TRUE(run.open());
  // A periodic checkpoint at 30 env steps (cadence), then rows up to 50 and a crash (no finish).
  while (agent.environmentSteps() < 50) {
    testing::runEpisodes(agent, env, 1);
    run.afterEpisode();
  }
  const std::size_t rows_written = curveRows(dir + "/" + RunFiles::kCurve).size();
  Agent resumed(testing::tinyConfig(), testing::toyMirror());
  config.start = RunStart::kResume;
  TrainingRun again(config, &resumed);
  ASSERT_TRUE(again.open());
  EXPECT_EQ(resumed.environmentSteps(), 30);
  const std::size_t rows_kept = curveRows(dir + "/" + RunFiles::kCurve).size();
  EXPECT_LT(rows_kept, rows_written);
  EXPECT_EQ(static_cast<std::int64_t>(rows_kept), resumed.episodes());
}

TEST(TrainingRun, ACheckpointIsSavedAtEveryMultipleOfTheCadenceInEnvironmentSteps) {
  const std::string dir = scratch("cadence");
  Agent agent(testing::tinyConfig(), testing::toyMirror());
  ToyEnv env(kEpisodeSteps);
  std::vector<std::int64_t> saved_at;
  TrainingRun run(runConfig(dir, 100), &agent, [&](const std::string& line) {
    if (line.rfind("periodic checkpoint", 0) == 0) saved_at.push_back(agent.environmentSteps());
  });
  ASSERT_TRUE(run.open());
  drive(run, agent, env);
  // Episodes of 10 training steps (evaluation steps do not count): at 30, 60, 90; the end saves too.
  EXPECT_EQ(saved_at, (std::vector<std::int64_t>{30, 60, 90}));
}

TEST(TrainingRun, AFailingCheckpointIsReportedAndTheRunGoesOn) {
  const std::string dir = scratch("unwritable");
  Agent agent(testing::tinyConfig(), testing::toyMirror());
  ToyEnv env(kEpisodeSteps);
  std::vector<std::string> lines;
  TrainingRun run(runConfig(dir, 40), &agent, [&](const std::string& line) { lines.push_back(line); });
  ASSERT_TRUE(run.open());
  // The checkpoint's path taken by a directory: every save fails.
  std::filesystem::create_directories(dir + "/" + RunFiles::kCheckpoint + "/blocked");
  drive(run, agent, env);
  const RunSummary summary = run.finish("budget");
  EXPECT_FALSE(summary.checkpoint_saved);
  EXPECT_EQ(agent.environmentSteps(), 40);  // training went on past the failed periodic one
  int failures = 0;
  for (const std::string& line : lines) failures += line.find("checkpoint failed") != std::string::npos;
  EXPECT_EQ(failures, 2);  // the periodic one at 30, the final one
  EXPECT_EQ(keyValues(dir + "/" + RunFiles::kDone).at("checkpoint_saved"), "false");
}

TEST(TrainingRun, FinishInsideAnEpisodeInterruptsItAndSaves) {
  const std::string dir = scratch("inside");
  Agent agent(testing::tinyConfig(), testing::toyMirror());
  TrainingRunConfig config = runConfig(dir, 0);  // no budget: the driver decides
  TrainingRun run(config, &agent);
  ASSERT_TRUE(run.open());
  EXPECT_FALSE(run.budgetReached());
  ToyEnv env(kEpisodeSteps);
  std::vector<double> obs = env.reset(0);
  StepInfo info = testing::firstStep();
  Eigen::VectorXf action = agent.observe(obs.data(), kObs, info);
  obs = env.step(action, &info);
  agent.observe(obs.data(), kObs, info);
  ASSERT_FALSE(agent.betweenEpisodes());
  const RunSummary summary = run.finish("shutdown requested");
  EXPECT_TRUE(summary.checkpoint_saved);
  EXPECT_TRUE(agent.betweenEpisodes());
  EXPECT_EQ(keyValues(dir + "/" + RunFiles::kDone).at("interrupted_episodes"), "1");
}

TEST(TrainingRun, TheProgressLineIsOneFormat) {
  StatisticsRow row;
  row.episode = 12;
  row.environment_steps = 11000;
  row.gradient_step = 1250;
  row.gradient_steps_per_second = 119.04;
  row.replay_size = 11000;
  EXPECT_EQ(TrainingRun::progressLine(row, 321.456, std::nan("")),
            "episode 12 train  env_steps 11000  grad_steps 1250  return 321.5  eval_return -  grad_steps/s 119.0  "
            "replay 11000");
  row.evaluation = true;
  EXPECT_EQ(TrainingRun::progressLine(row, 321.456, 400), "");  // inside its block
  row.evaluation_mean_return = 400;
  row.righting_rate = 0.25;
  row.upright_return = 800;
  EXPECT_EQ(TrainingRun::progressLine(row, 321.456, 400),
            "episode 12 eval   env_steps 11000  grad_steps 1250  return 321.5  eval_return 400.0  righting 0.25  "
            "upright_return 800.0  grad_steps/s 119.0  replay 11000");
}

TEST(TrainingRun, BadSettingsAreRefusedByName) {
  Agent agent(testing::tinyConfig(), testing::toyMirror());
  const auto refused = [&](TrainingRunConfig config, const std::string& field) {
    try {
      TrainingRun run(config, &agent);
      ADD_FAILURE() << field << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  TrainingRunConfig good = runConfig(scratch("bad"), 10);
  TrainingRunConfig c = good;
  c.output_dir.clear();
  refused(c, "output_dir");
  c = good;
  c.environment_step_budget = -1;
  refused(c, "environment_step_budget");
  c = good;
  c.checkpoint_every_steps = -5;
  refused(c, "checkpoint_every_steps");
  c = good;
  c.start = RunStart::kFile;
  refused(c, "resume_file");
  // A checkpoint file that is not there: named, and the directory holds nothing new.
  c = good;
  c.start = RunStart::kFile;
  c.resume_file = good.output_dir + "/missing.bin";
  TrainingRun run(c, &agent);
  try {
    run.open();
    ADD_FAILURE() << "a missing checkpoint was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.bin"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(good.output_dir + "/" + RunFiles::kCurve));
}

}  // namespace
}  // namespace quadruped_mpo

namespace quadruped_mpo {
namespace {

TEST(LearnerThread, StepsAFreeRunningAgentUntilStoppedAndRefusesALockstepOne) {
  AgentConfig config = testing::tinyConfig();
  Agent lockstep(config, testing::toyMirror());
  EXPECT_THROW(LearnerThread refused(&lockstep), std::logic_error);
  config.schedule = LearnerSchedule::kFreeRunning;
  Agent agent(config, testing::toyMirror());
  ToyEnv env(kEpisodeSteps);
  {
    LearnerThread thread(&agent);
    // Acting fills the replay; the thread learns from it meanwhile. Acting is bounded by a deadline
    // rather than a count of episodes: on a fast core 200 toy episodes end inside the thread's first
    // 5 ms nap, before it has looked at the replay once.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (agent.gradientSteps() < 20 && std::chrono::steady_clock::now() < deadline) {
      testing::runEpisodes(agent, env, 1);
    }
    thread.stop();
  }
  EXPECT_GE(agent.gradientSteps(), 1);
  const std::int64_t after_stop = agent.gradientSteps();
  testing::runEpisodes(agent, env, 2);  // nothing steps it any more
  EXPECT_EQ(agent.gradientSteps(), after_stop);
}

}  // namespace
}  // namespace quadruped_mpo
