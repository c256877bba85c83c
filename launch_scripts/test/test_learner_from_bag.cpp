// rostest (learner_from_bag.test): a live lockstep run recorded with train.launch record:=true,
// then train_from_bag on that bag without a sim: the replay it builds is the live learner's,
// transition by transition, and (same seed, same schedule) so is the learning curve.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <memory>

#include "learner_test_helpers.h"
#include "node_api.h"
#include "quadruped_mpo/agent.h"
#include "quadruped_symmetry/move_mirror.h"

using namespace quadruped_launch_test;

namespace {

std::string dir() {
  std::string value;
  ros::NodeHandle("~").getParam("dir", value);
  return value;
}

// The agent both runs were configured with (learner_from_bag.test's values), to read their checkpoints.
std::unique_ptr<quadruped_mpo::Agent> makeAgent() {
  int seed = 0;
  ros::NodeHandle("~").getParam("seed", seed);
  quadruped_mpo::AgentConfig config;
  config.mpo.augmentation = true;
  config.mpo.seed = static_cast<std::uint64_t>(seed);
  config.mpo.batch_size = 16;
  config.mpo.policy_layers = {16, 16};
  config.mpo.critic_layers = {16, 16};
  config.mpo.min_replay_size = 50;
  config.mpo.policy_learning_rate = config.mpo.critic_learning_rate = 1e-3f;
  config.evaluation_interval = 2;
  config.evaluation_episodes = 1;
  const quadruped_symmetry::SagittalMirror mirror = quadruped_symmetry::deriveMoveMirror();
  return std::make_unique<quadruped_mpo::Agent>(config, quadruped_mpo::MpoMirror{mirror.observation, mirror.action});
}

// Runs a program to its end; its exit status (-1 if it could not start).
int runProgram(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::vector<std::string> copy = args;
    for (std::string& s : copy) argv.push_back(&s[0]);
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(LearnerFromBag, TheBagGivesTheSameReplayAsTheLiveRun) {
  // The live run ends on its own; then the recorder is stopped so that it closes the bag.
  ASSERT_TRUE(waitForDone(dir() + "/live", 120.0)) << "the live learner did not finish";
  std::string why;
  ASSERT_TRUE(shutdownNode("/record", "test_learner_from_bag: the run is over", &why)) << why;
  const std::string bag = dir() + "/training.bag";
  ASSERT_TRUE(spinUntil([&] { return fileExists(bag) && !fileExists(bag + ".active"); }, 30.0))
      << "rosbag record did not close " << bag;

  // Offline: no sim, no master needed; the live run's options.
  int seed = 0;
  ros::NodeHandle("~").getParam("seed", seed);
  const std::string offline = dir() + "/offline";
  ASSERT_EQ(runProgram({"rosrun", "quadruped_mpo", "train_from_bag", "--bag", bag, "--output-dir", offline,
                        "--condition", "augmented", "--seed", std::to_string(seed), "--batch-size", "16",
                        "--policy-layers", "16,16", "--critic-layers", "16,16", "--min-replay", "50",
                        "--eval-interval", "2", "--eval-episodes", "1", "--learning-rate", "1e-3", "--quiet"}),
            0);
  const auto counts = readKeyValues(offline + "/done");
  std::cout << "train_from_bag: steps_read " << counts.at("steps_read") << ", steps_fed " << counts.at("steps_fed")
            << ", missing_actions " << counts.at("missing_actions") << "\n";
  EXPECT_EQ(counts.at("missing_actions"), "0");
  EXPECT_EQ(counts.at("broken_episodes"), "0");
  EXPECT_EQ(counts.at("unanswered_starts"), "1");  // the sim's own first episode, before the learner's reset
  EXPECT_EQ(counts.at("interrupted_episodes"), "0");

  // The two replays, transition by transition.
  const auto live_agent = makeAgent(), bag_agent = makeAgent();
  quadruped_mpo::Agent& live = *live_agent;
  quadruped_mpo::Agent& from_bag = *bag_agent;
  live.load(dir() + "/live/checkpoint.bin");
  from_bag.load(offline + "/checkpoint.bin");
  ASSERT_EQ(live.replaySize(), 300);
  ASSERT_EQ(from_bag.replaySize(), live.replaySize());
  int differing = 0;
  for (std::int64_t i = 0; i < live.replaySize(); ++i) {
    const quadruped_mpo::Transition a = live.replay().at(i), b = from_bag.replay().at(i);
    const bool same = a.observation == b.observation && a.action == b.action && a.reward == b.reward &&
                      a.discount == b.discount && a.next_observation == b.next_observation;
    if (!same && differing++ == 0) ADD_FAILURE() << "transition " << i << " differs";
  }
  EXPECT_EQ(differing, 0);
  EXPECT_EQ(from_bag.episodes(), live.episodes());
  EXPECT_EQ(from_bag.environmentSteps(), live.environmentSteps());
  EXPECT_EQ(from_bag.evaluationSteps(), live.evaluationSteps());

  // Same seed, same data, same lockstep schedule: the same curve (wall-clock rate aside).
  std::string difference;
  const Csv live_curve = readCsv(dir() + "/live/learning_curve.csv");
  const Csv offline_curve = readCsv(offline + "/learning_curve.csv");
  EXPECT_EQ(live_curve.rows.size(), offline_curve.rows.size());
  EXPECT_EQ(curveDifferences(live_curve, offline_curve, &difference), 0) << difference;
}

TEST(LearnerFromBag, ABadBagIsRefusedNamingIt) {
  const std::string not_a_bag = dir() + "/not_a.bag";
  std::ofstream(not_a_bag) << "this is not a bag";
  EXPECT_EQ(runProgram({"rosrun", "quadruped_mpo", "train_from_bag", "--bag", not_a_bag, "--output-dir",
                        dir() + "/bad", "--quiet"}),
            1);
  EXPECT_EQ(runProgram({"rosrun", "quadruped_mpo", "train_from_bag", "--output-dir", dir() + "/bad"}), 2);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_learner_from_bag");
  ros::NodeHandle nh;
  const int result = RUN_ALL_TESTS();
  // A passing run leaves nothing in /tmp; a failing one keeps its files to look at.
  if (result == 0) removeRunDirectory();
  return result;
}
