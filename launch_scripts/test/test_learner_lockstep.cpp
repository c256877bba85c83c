// rostest of the learner node in lockstep through the real graph (learner_lockstep.test):
// statistics arrive, the replay grows by one transition per training step, a checkpoint is
// written, the curve equals the in-process runner's with the same settings, and a restarted
// learner continues from the checkpoint exactly as an uninterrupted in-process run does, and
// Ctrl-C lets the running episode end, saves and exits.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <csignal>
#include <memory>

#include "learner_test_helpers.h"

using namespace quadruped_launch_test;

namespace {

StatisticsLog* g_statistics = nullptr;
constexpr std::int64_t kFirstBudget = 300;   // the .test's max_environment_steps
constexpr std::int64_t kSecondBudget = 500;  // the restarted learner's

std::string dir() {
  std::string d;
  ros::NodeHandle("~").getParam("dir", d);
  return d;
}

std::string file(const char* name) { return dir() + "/" + name; }

// The .test's condition (augmented by default; `rostest ... condition:=equivariant` runs the same
// checks for another).
std::string condition() {
  std::string c = "augmented";
  ros::NodeHandle("~").getParam("condition", c);
  return c;
}

// The .test's learner schedule (lockstep by default; learner_pipelined.test: pipelined).
std::string mode() {
  std::string m = "lockstep";
  ros::NodeHandle("~").getParam("mode", m);
  return m;
}

// Equal, or both NaN; relative tolerance for the CSV's 9 significant digits.
void expectClose(double message, const std::string& csv, const std::string& what) {
  const double value = std::stod(csv);
  if (std::isnan(value) || std::isnan(message)) {
    EXPECT_EQ(std::isnan(value), std::isnan(message)) << what << ": " << message << " against " << csv;
    return;
  }
  EXPECT_NEAR(message, value, 1e-7 * std::max(1.0, std::fabs(value))) << what;
}

}  // namespace

TEST(LearnerLockstep, TrainsThroughTheGraphAndCheckpoints) {
  ASSERT_TRUE(waitForDone(dir(), 90.0)) << "the learner wrote no " << file("done");
  spinFor(0.5);  // the last statistics
  const auto done = readKeyValues(file("done"));
  EXPECT_EQ(done.at("reason"), "the budget was reached");
  EXPECT_EQ(done.at("checkpoint_saved"), "true");
  EXPECT_TRUE(fileExists(file("checkpoint.bin")));
  EXPECT_EQ(std::stoll(done.at("environment_steps")), kFirstBudget);
  EXPECT_EQ(done.at("interrupted_episodes"), "0");
  // The run went on the .test's schedule (settings.yaml's run section names it).
  EXPECT_NE(readText(file("settings.yaml")).find("  schedule: " + mode() + "\n"), std::string::npos);

  // A statistics row per episode: train, train, eval, train (evaluation_interval 2, 100 steps each).
  const auto rows = g_statistics->rows();
  ASSERT_EQ(rows.size(), 4u);
  const std::int64_t expected_steps[] = {100, 200, 200, 300};
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].condition, condition());
    EXPECT_EQ(rows[i].episodes, i + 1);
    EXPECT_EQ(static_cast<std::int64_t>(rows[i].environment_steps), expected_steps[i]) << "row " << i;
    // One n-step transition per training step (the episode's pending ones flushed at its end);
    // the evaluation episode adds none.
    EXPECT_EQ(rows[i].replay_size, rows[i].environment_steps) << "row " << i;
  }
  EXPECT_TRUE(std::isnan(rows[0].evaluation_return));
  EXPECT_FALSE(std::isnan(rows[2].evaluation_return));
  EXPECT_GT(rows[3].gradient_steps, rows[1].gradient_steps);  // learning started (min replay 50)
  EXPECT_TRUE(std::isfinite(rows[3].critic_loss));
  EXPECT_TRUE(std::isfinite(rows[3].policy_mirror_error));
  // Augmented: every sampled transition is learnt from twice, as itself and mirrored (the other
  // conditions learn from the mirror without mirrored transitions).
  EXPECT_EQ(done.at("replay_size"), "300");
  EXPECT_EQ(done.at("mirrored_transitions"), condition() == "augmented" ? "300" : "0");
  std::cout << "replay_size " << done.at("replay_size") << ", mirrored " << done.at("mirrored_transitions")
            << ", gradient steps " << done.at("gradient_steps") << "\n";
}

TEST(LearnerLockstep, SameCurveAsInProcess) {
  ASSERT_TRUE(fileExists(file("done")));
  // The uninterrupted in-process run of the restarted learner's budget (the next test continues to it).
  quadruped_mpo::ExperimentConfig config = inProcessConfig(ros::NodeHandle("~"), dir() + "/inprocess", kSecondBudget);
  quadruped_mpo::runExperiment(config, std::cout);
  // The same settings on both paths, field by field.
  const std::string settings = agentSettings(file("settings.yaml"));
  EXPECT_NE(settings.find("batch_size:"), std::string::npos) << settings;
  EXPECT_EQ(settings, agentSettings(dir() + "/inprocess/settings.yaml"));

  const Csv ros_curve = readCsv(file("learning_curve.csv"));
  const Csv in_process = readCsv(dir() + "/inprocess/learning_curve.csv");
  ASSERT_EQ(ros_curve.rows.size(), 4u);
  ASSERT_GE(in_process.rows.size(), 4u);
  std::string why;
  EXPECT_EQ(curveDifferences(ros_curve, in_process, &why), 0) << why;

  // The statistics messages carry the same numbers.
  const auto rows = g_statistics->rows();
  ASSERT_EQ(rows.size(), 4u);
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& r = in_process.rows[i];
    const std::string at = "row " + std::to_string(i + 1) + " ";
    EXPECT_EQ(std::to_string(rows[i].gradient_steps), r[in_process.column("gradient_step")]) << at;
    EXPECT_EQ(std::to_string(rows[i].environment_steps), r[in_process.column("environment_steps")]) << at;
    expectClose(rows[i].critic_loss, r[in_process.column("critic_loss")], at + "critic_loss");
    expectClose(rows[i].policy_loss, r[in_process.column("policy_loss")], at + "policy_loss");
    expectClose(rows[i].temperature, r[in_process.column("temperature")], at + "temperature");
    expectClose(rows[i].q_mean, r[in_process.column("q_mean")], at + "q_mean");
    expectClose(rows[i].policy_mirror_error, r[in_process.column("policy_mirror_error")], at + "policy_mirror_error");
  }
}

TEST(LearnerLockstep, RestartedLearnerResumesFromTheCheckpoint) {
  ASSERT_TRUE(fileExists(file("done")));
  const auto before = readKeyValues(file("done"));
  const size_t messages_before = g_statistics->all().size();
  std::remove(file("done").c_str());
  // The same node name, so the launch's parameters serve it; resume from its directory.
  const pid_t pid = startLearner({"__name:=learner", "_resume:=auto",
                                  "_max_environment_steps:=" + std::to_string(kSecondBudget)});
  ASSERT_GT(pid, 0);
  const bool finished = waitForDone(dir(), 90.0);
  int status = 0;
  if (!finished) kill(pid, SIGINT);
  waitpid(pid, &status, 0);
  ASSERT_TRUE(finished) << "the restarted learner wrote no done marker";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "exit status " << status;
  spinFor(0.5);

  // Then its first row continues the counters: episode 5, env steps 400, more gradient steps than before.
  std::vector<quadruped_msgs::LearnerStatistics> later(g_statistics->all().begin() + messages_before,
                                                       g_statistics->all().end());
  ASSERT_GE(later.size(), 2u) << "no statistics from the restarted learner";
  // Its start message: the checkpoint's counters, where the first learner stopped.
  EXPECT_EQ(later[0].episodes, std::stoull(before.at("episodes")));
  EXPECT_EQ(later[0].environment_steps, std::stoull(before.at("environment_steps")));
  EXPECT_EQ(later[0].gradient_steps, std::stoull(before.at("gradient_steps")));
  EXPECT_EQ(later[1].episodes, 5u);
  EXPECT_EQ(later[1].environment_steps, 400u);
  EXPECT_GT(later[1].gradient_steps, std::stoull(before.at("gradient_steps")));
  const auto after = readKeyValues(file("done"));
  EXPECT_EQ(std::stoll(after.at("environment_steps")), kSecondBudget);
  EXPECT_EQ(after.at("replay_size"), std::to_string(kSecondBudget));

  // The curve, appended after the checkpoint's episode, is the uninterrupted in-process curve.
  const Csv ros_curve = readCsv(file("learning_curve.csv"));
  const Csv in_process = readCsv(dir() + "/inprocess/learning_curve.csv");
  EXPECT_EQ(ros_curve.rows.size(), in_process.rows.size());
  std::string why;
  EXPECT_EQ(curveDifferences(ros_curve, in_process, &why), 0) << why;
}

TEST(LearnerLockstep, CtrlCEndsTheEpisodeSavesAndExits) {
  ASSERT_TRUE(fileExists(file("done")));
  const auto before = readKeyValues(file("done"));
  const size_t messages_before = g_statistics->all().size();
  std::remove(file("done").c_str());
  // No budget: it would run until stopped.
  const pid_t pid = startLearner({"__name:=learner", "_resume:=auto", "_max_environment_steps:=0"});
  ASSERT_GT(pid, 0);
  const bool running = spinUntil([&] { return g_statistics->all().size() >= messages_before + 2; }, 60.0);
  kill(pid, SIGINT);  // what Ctrl-C sends
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(running) << "the learner published no statistics";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "exit status " << status;
  ASSERT_TRUE(fileExists(file("done")));
  const auto after = readKeyValues(file("done"));
  EXPECT_EQ(after.at("reason"), "shutdown requested");
  // The sim still answered, so the running episode ended and the agent saved at its end.
  EXPECT_EQ(after.at("checkpoint_saved"), "true");
  const std::int64_t steps = std::stoll(after.at("environment_steps"));
  EXPECT_GT(steps, std::stoll(before.at("environment_steps")));
  EXPECT_EQ(steps % 100, 0) << "saved inside an episode";
  EXPECT_EQ(after.at("replay_size"), after.at("environment_steps"));
  EXPECT_EQ(after.at("interrupted_episodes"), "0");
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_learner_lockstep");
  ros::NodeHandle nh;
  g_statistics = new StatisticsLog;
  const int result = RUN_ALL_TESTS();
  // A passing run leaves nothing in /tmp; a failing one keeps its files to look at.
  if (result == 0) removeRunDirectory();
  return result;
}
