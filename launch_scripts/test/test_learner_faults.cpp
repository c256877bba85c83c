// rostest (learner_faults.test): what happens to a training run when its processes die.
//  - SIGKILL of the learner mid-training, then a new learner with ~resume:=auto: it resumes from
//    the last periodic checkpoint (whole: it loads), the sim (the same process) waited in lockstep
//    and goes on, and the run ends at its budget with a curve that has every episode once.
//  - SIGKILL of the sim under a running learner, respawned by roslaunch: the learner sees the new
//    session, ends the episode it was in (an interrupted episode, no transition across the two),
//    resets the new sim and trains on to its budget.
//  - Ctrl-C while the sim cannot finish the episode (paused, as when a whole launch stops): the
//    learner ends the episode where it is and still saves a checkpoint that resumes.
#include <gtest/gtest.h>
#include <quadruped_msgs/EnvStep.h>
#include <std_srvs/Empty.h>
#include <signal.h>
#include <sys/wait.h>

#include <set>

#include "learner_test_helpers.h"
#include "node_api.h"

using namespace quadruped_launch_test;

namespace {

constexpr int kEpisodeSteps = 50;        // learner_faults.test
constexpr int kCheckpointEvery = 200;    // env steps
// Budgets large enough that a kill lands mid-run (a lockstep run of these tiny networks goes at
// about a thousand steps a second) and checkpoints are written often (more chances to be killed
// in the middle of one).
constexpr std::int64_t kFirstBudget = 3000;
constexpr std::int64_t kSecondBudget = 6000;

StatisticsLog* g_statistics = nullptr;

std::string dir() {
  std::string value;
  ros::NodeHandle("~").getParam("dir", value);
  return value;
}
std::string file(const std::string& name) { return dir() + "/" + name; }

// The sim's steps as they arrive: which sessions (sim processes) sent them.
class StepLog {
 public:
  StepLog() { sub_ = nh_.subscribe("/step", 5000, &StepLog::onStep, this); }
  std::size_t count() const { return count_; }
  const std::vector<std::uint64_t>& sessions() const { return sessions_; }

 private:
  void onStep(const quadruped_msgs::EnvStep::ConstPtr& msg) {
    ++count_;
    if (sessions_.empty() || sessions_.back() != msg->session) sessions_.push_back(msg->session);
  }
  ros::NodeHandle nh_;
  ros::Subscriber sub_;
  std::size_t count_ = 0;
  std::vector<std::uint64_t> sessions_;
};
StepLog* g_steps = nullptr;

// A small, fast learner on the test's sim; the same parameters every start (and ~resume:=auto).
pid_t startSmallLearner(std::int64_t budget) {
  return startLearner({"__name:=learner", "_checkpoint_dir:=" + dir(), "_resume:=auto", "_condition:=normal",
                       "_use_mirror:=false", "_policy_layers:=16,16", "_critic_layers:=16,16", "_batch_size:=16",
                       "_learner_steps_per_env_step:=8", "_min_replay_size:=50", "_evaluation_interval:=0",
                       "_statistics_period:=0.1",
                       "_wait_for_subscribers:=1",  // its start message (where it resumed) reaches us
                       "_checkpoint_every_steps:=" + std::to_string(kCheckpointEvery),
                       "_max_environment_steps:=" + std::to_string(budget)});
}

// Waits for a started learner to write its done marker and exit; SIGINT if it does not.
void expectFinishes(pid_t pid, double timeout) {
  const bool finished = waitForDone(dir(), timeout);
  if (!finished) kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(finished) << "the learner wrote no done marker in " << timeout << " s";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "exit status " << status;
}

std::uint64_t latestSteps() {
  return g_statistics->all().empty() ? 0 : g_statistics->all().back().environment_steps;
}

// Every episode of the curve once, in order (a resumed run drops the rows after its checkpoint).
void expectEpisodesOnce(const Csv& curve) {
  const int episode = curve.column("episode");
  ASSERT_GE(episode, 0);
  for (std::size_t r = 0; r < curve.rows.size(); ++r) {
    EXPECT_EQ(curve.rows[r][episode], std::to_string(r + 1)) << "row " << r + 1;
  }
}

}  // namespace

TEST(LearnerFaults, SigkillOfTheLearnerResumesFromItsLastCheckpoint) {
  std::filesystem::create_directories(dir());
  const pid_t first = startSmallLearner(kFirstBudget);
  ASSERT_GT(first, 0);
  // Past the second periodic checkpoint, in the middle of an episode.
  const bool running = spinUntil(
      [&] { return latestSteps() > 2 * kCheckpointEvery + 10 && latestSteps() % kEpisodeSteps > 10; }, 90.0);
  kill(first, SIGKILL);
  waitpid(first, nullptr, 0);
  spinFor(0.3);  // what it published before it died
  const std::uint64_t steps_at_kill = latestSteps();
  ASSERT_TRUE(running) << "the learner did not get past 410 env steps (at " << latestSteps() << ")";
  ASSERT_TRUE(fileExists(file("checkpoint.bin")));
  EXPECT_FALSE(fileExists(file("done"))) << "a killed learner cannot have finished";

  // The sim waits in lockstep for the answer that never comes: no step while no learner runs.
  const std::size_t steps_before = g_steps->count();
  spinFor(1.0);
  EXPECT_EQ(g_steps->count(), steps_before) << "the lockstep sim stepped without a learner";

  // A new learner resumes from the checkpoint: its start message says it is at a checkpoint step (a multiple of the period, and not beyond the next one after its last statistics: it may
  // have saved once more between its last message and the kill).
  const std::size_t messages_before = g_statistics->all().size();
  const pid_t second = startSmallLearner(kFirstBudget);
  ASSERT_GT(second, 0);
  expectFinishes(second, 120.0);
  spinFor(0.3);
  ASSERT_GT(g_statistics->all().size(), messages_before) << "no statistics from the resumed learner";
  const std::uint64_t resumed_at = g_statistics->all()[messages_before].environment_steps;
  EXPECT_EQ(resumed_at % kCheckpointEvery, 0u) << "resumed at " << resumed_at;
  EXPECT_GE(resumed_at, 2u * kCheckpointEvery);
  EXPECT_LE(resumed_at, steps_at_kill + kCheckpointEvery);
  EXPECT_LT(resumed_at, static_cast<std::uint64_t>(kFirstBudget));
  std::cout << "killed at " << steps_at_kill << " env steps, resumed at " << resumed_at << "\n";

  const auto done = readKeyValues(file("done"));
  EXPECT_EQ(std::stoll(done.at("environment_steps")), kFirstBudget);
  EXPECT_EQ(done.at("replay_size"), done.at("environment_steps"));
  EXPECT_EQ(done.at("checkpoint_saved"), "true");
  expectEpisodesOnce(readCsv(file("learning_curve.csv")));
  // One sim process throughout: it waited, it was not restarted.
  EXPECT_EQ(g_steps->sessions().size(), 1u);
}

TEST(LearnerFaults, ASimRestartedUnderTheLearnerStartsANewEpisode) {
  ASSERT_TRUE(fileExists(file("done")));
  std::remove(file("done").c_str());
  const pid_t learner = startSmallLearner(kSecondBudget);
  ASSERT_GT(learner, 0);
  const bool running = spinUntil([&] { return latestSteps() > kFirstBudget + 200 && latestSteps() % kEpisodeSteps > 10; }, 90.0);
  if (!running) kill(learner, SIGINT);
  ASSERT_TRUE(running) << "the resumed learner did not get going (at " << latestSteps() << ")";
  // Kill it inside an episode, not between two (the learner spends a good part of its time
  // between episodes writing checkpoints): paused, the sim holds the learner's next answer, so
  // the learner waits in the middle of an episode.
  std_srvs::Empty pause;
  ASSERT_TRUE(ros::service::call("/pause", pause)) << "the sim's pause service failed";
  spinFor(1.5);  // room for a checkpoint write and the reset after it
  std::string why;
  const int sim_pid = pidOfNode("/sim", &why);
  ASSERT_GT(sim_pid, 0) << why;
  kill(sim_pid, SIGKILL);  // roslaunch respawns it

  expectFinishes(learner, 150.0);
  spinFor(0.3);
  // Steps came from two sim processes, the second one after the first.
  ASSERT_EQ(g_steps->sessions().size(), 2u);
  EXPECT_EQ(std::set<std::uint64_t>(g_steps->sessions().begin(), g_steps->sessions().end()).size(), 2u);
  const int new_pid = pidOfNode("/sim", &why);
  EXPECT_GT(new_pid, 0) << why;
  EXPECT_NE(new_pid, sim_pid);

  const auto done = readKeyValues(file("done"));
  // The run stops at the end of the episode that reaches the budget; the cut episode was shorter.
  EXPECT_GE(std::stoll(done.at("environment_steps")), kSecondBudget);
  EXPECT_LT(std::stoll(done.at("environment_steps")), kSecondBudget + kEpisodeSteps);
  // The episode the restart cut is an interrupted one: its transitions went to the replay up to
  // the last step the old sim sent, none joins it to the new sim's first step.
  EXPECT_EQ(done.at("interrupted_episodes"), "1");
  EXPECT_EQ(done.at("replay_size"), done.at("environment_steps"));
  expectEpisodesOnce(readCsv(file("learning_curve.csv")));
}

TEST(LearnerFaults, CtrlCWhileTheSimCannotFinishTheEpisodeStillSaves) {
  // What Ctrl-C of a whole launch does: the sims stop too, the running episode never ends. A paused
  // sim plays that part; after ~shutdown_grace the learner ends the episode where it is and saves.
  ASSERT_TRUE(fileExists(file("done")));
  const auto before = readKeyValues(file("done"));
  std::remove(file("done").c_str());
  const pid_t learner = startLearner({"__name:=learner", "_resume:=auto", "_max_environment_steps:=0",
                                      "_shutdown_grace:=0.5"});
  ASSERT_GT(learner, 0);
  const std::uint64_t start = std::stoull(before.at("environment_steps"));
  const bool running = spinUntil([&] { return latestSteps() > start + 100; }, 60.0);
  std_srvs::Empty pause;
  const bool paused = ros::service::call("/pause", pause);
  spinFor(1.5);  // room for a checkpoint write and the reset after it
  kill(learner, SIGINT);
  int status = 0;
  waitpid(learner, &status, 0);
  ASSERT_TRUE(running) << "the learner did not get going";
  ASSERT_TRUE(paused) << "the sim's pause service failed";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "exit status " << status;
  const auto after = readKeyValues(file("done"));
  EXPECT_EQ(after.at("checkpoint_saved"), "true");
  EXPECT_EQ(std::stoll(after.at("interrupted_episodes")), std::stoll(before.at("interrupted_episodes")) + 1);
  EXPECT_EQ(after.at("replay_size"), after.at("environment_steps"));

  // The checkpoint it saved resumes: a learner started on it publishes its counters and goes on.
  std_srvs::Empty unpause;
  ASSERT_TRUE(ros::service::call("/unpause", unpause));
  std::remove(file("done").c_str());
  const std::size_t messages_before = g_statistics->all().size();
  const std::int64_t saved_steps = std::stoll(after.at("environment_steps"));
  const pid_t resumed = startSmallLearner(saved_steps + 100);
  ASSERT_GT(resumed, 0);
  expectFinishes(resumed, 60.0);
  spinFor(0.3);
  ASSERT_GT(g_statistics->all().size(), messages_before);
  EXPECT_EQ(static_cast<std::int64_t>(g_statistics->all()[messages_before].environment_steps), saved_steps);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_learner_faults");
  ros::NodeHandle nh;
  g_statistics = new StatisticsLog;
  g_steps = new StepLog;
  const int result = RUN_ALL_TESTS();
  // A passing run leaves nothing in /tmp; a failing one keeps its files to look at.
  if (result == 0) removeRunDirectory();
  return result;
}
