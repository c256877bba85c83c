// rostest (learner_from_bag.test): a live lockstep run recorded with train.launch record:=true
// under CPU load, then train_from_bag on that bag alone (no sim, no option but --output-dir): the
// bag holds every step the learner handled and every action it sent, the replay train_from_bag
// builds is the live learner's, transition by transition, and (same seed, same schedule) so is the
// learning curve. With record_viz the bag also holds what a replay in rviz needs (/clock, tf, the
// joint states), stamped with the run's sim time, and train_from_bag passes over it.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <set>

#include <quadruped_msgs/EnvStep.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_msgs/TFMessage.h>

#include "learner_test_helpers.h"
#include "node_api.h"
#include "quadruped_mpo/agent/agent.h"
#include "quadruped_symmetry/move_mirror.h"

using namespace quadruped_launch_test;

namespace {

}  // namespace

TEST(LearnerFromBag, TheBagGivesTheSameReplayAsTheLiveRun) {
  // The live run ends on its own; the learner closes its bag as it finishes.
  ASSERT_TRUE(waitForDone(testDir() + "/live", 120.0)) << "the live learner did not finish";
  const std::string bag = testDir() + "/training.bag";
  ASSERT_TRUE(fileExists(bag)) << "the learner wrote no " << bag;

  // Offline: no sim, no master needed, no option but the output: the bag carries the live run's.
  const std::string offline = testDir() + "/offline";
  ASSERT_EQ(runProgram({"rosrun", "quadruped_mpo", "train_from_bag", "--bag", bag, "--output-dir", offline, "--quiet"}), 0);
  const auto counts = readKeyValues(offline + "/done");
  // The live run's agent settings, read from the bag.
  EXPECT_EQ(agentSettings(offline + "/settings.yaml"), agentSettings(testDir() + "/live/settings.yaml"));
  const auto live_done = readKeyValues(testDir() + "/live/done");
  std::cout << "train_from_bag: steps_read " << counts.at("steps_read") << ", steps_fed " << counts.at("steps_fed")
            << ", actions_read " << counts.at("actions_read") << ", missing_actions " << counts.at("missing_actions")
            << "\n";
  // Every step the learner handled (its first steps, training and evaluation steps) and one action
  // for each step but an episode's last, nothing stale, nothing missing.
  const long long episodes = std::stoll(live_done.at("episodes"));
  const long long handled = std::stoll(live_done.at("environment_steps")) + std::stoll(live_done.at("evaluation_steps")) + episodes;
  EXPECT_EQ(std::stoll(counts.at("steps_read")), handled);
  EXPECT_EQ(std::stoll(counts.at("steps_fed")), handled);
  EXPECT_EQ(std::stoll(counts.at("actions_read")), handled - episodes);
  EXPECT_EQ(counts.at("stale_steps"), "0");
  EXPECT_EQ(counts.at("missing_actions"), "0");
  EXPECT_EQ(counts.at("broken_episodes"), "0");
  EXPECT_EQ(counts.at("unanswered_starts"), "0");  // only what the learner handled: its resets' episodes
  EXPECT_EQ(counts.at("interrupted_episodes"), "0");

  // The two replays, transition by transition.
  const auto live_agent = loadAgent(testDir() + "/live/checkpoint.bin");
  const auto bag_agent = loadAgent(offline + "/checkpoint.bin");
  quadruped_mpo::Agent& live = *live_agent;
  quadruped_mpo::Agent& from_bag = *bag_agent;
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
  const Csv live_curve = readCsv(testDir() + "/live/learning_curve.csv");
  const Csv offline_curve = readCsv(offline + "/learning_curve.csv");
  EXPECT_EQ(live_curve.rows.size(), offline_curve.rows.size());
  EXPECT_EQ(curveDifferences(live_curve, offline_curve, &difference), 0) << difference;
}

TEST(LearnerFromBag, TheBagHoldsWhatRvizReplaysOnTheRunsSimTime) {
  ASSERT_TRUE(waitForDone(testDir() + "/live", 120.0)) << "the live learner did not finish";
  rosbag::Bag bag(testDir() + "/training.bag", rosbag::bagmode::Read);
  std::map<std::string, int> count;
  std::set<std::pair<std::string, std::string>> dynamic, statics;  // (parent, child) on /tf, /tf_static
  double last_step = 0.0, worst_clock_gap = 0.0;
  ros::Time latest;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    ++count[m.getTopic()];
    latest = std::max(latest, m.getTime());
    if (m.getTopic() == "/step") last_step = std::max(last_step, m.instantiate<quadruped_msgs::EnvStep>()->header.stamp.toSec());
    if (m.getTopic() == "/clock") {
      // The bag's time is the clock's (rviz keeps 10 s of tf): rosbag play's clock option replays it.
      worst_clock_gap = std::max(worst_clock_gap, std::fabs((m.getTime() - m.instantiate<rosgraph_msgs::Clock>()->clock).toSec()));
    }
    if (m.getTopic() == "/tf" || m.getTopic() == "/tf_static") {
      const tf2_msgs::TFMessage::ConstPtr tf = m.instantiate<tf2_msgs::TFMessage>();
      for (const auto& t : tf->transforms) (m.getTopic() == "/tf" ? dynamic : statics).insert({t.header.frame_id, t.child_frame_id});
    }
  }
  bag.close();
  for (const std::string topic : {"/clock", "/tf", "/tf_static", "/joint_states", "/mirrored/joint_states"}) {
    EXPECT_GT(count[topic], 0) << "no " << topic << " in the bag";
  }
  // The robot (the sim's odom -> base_link, robot_state_publisher's legs and fixed base_link ->
  // torso) and the twin beside it.
  std::string frames;
  for (const auto& [parent, child] : dynamic) frames += " " + parent + "->" + child;
  frames += "; static:";
  for (const auto& [parent, child] : statics) frames += " " + parent + "->" + child;
  EXPECT_EQ(dynamic.count({"odom", "base_link"}), 1u) << frames;
  EXPECT_EQ(dynamic.count({"torso", "hip_front_left"}), 1u) << frames;
  EXPECT_EQ(dynamic.count({"odom", "mirrored/base_link"}), 1u) << frames;
  EXPECT_EQ(statics.count({"base_link", "torso"}), 1u) << frames;
  EXPECT_EQ(statics.count({"mirrored/base_link", "mirrored/torso"}), 1u) << frames;
  // Sim time, not wall time: nothing later than the run's last step by more than a few steps.
  EXPECT_GT(last_step, 0.0);
  EXPECT_LT(latest.toSec(), last_step + 10.0) << "the bag's time is not the run's sim time";
  EXPECT_LT(worst_clock_gap, 10.0);
}

// The files of a run directory and their contents: what reading a run must leave as it was.
std::map<std::string, std::string> runFiles(const std::string& run) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(run)) {
    std::ifstream in(entry.path(), std::ios::binary);
    files[entry.path().filename().string()] = std::string(std::istreambuf_iterator<char>(in), {});
  }
  return files;
}

TEST(LearnerFromBag, EvaluateGaitSymmetryAndThePlayerReadTheNodesAndTheBagsRunsAndWriteNothing) {
  const std::string live = testDir() + "/live", offline = testDir() + "/offline";
  ASSERT_TRUE(fileExists(offline + "/checkpoint.bin")) << "the first test made no offline run";
  const auto live_before = runFiles(live), offline_before = runFiles(offline);
  for (const std::string& run : {live, offline}) {
    EXPECT_EQ(runProgram({"rosrun", "quadruped_mpo", "evaluate", "--checkpoint", run + "/checkpoint.bin", "--episodes",
                          "2", "--episode-steps", "50"}),
              0)
        << run;
    EXPECT_EQ(runProgram({"rosrun", "quadruped_mpo", "gait_symmetry", "--run-dir", run, "--episodes", "1"}), 0) << run;
  }
  // The policy player on the live graph's sim (the learner is done; the sim still runs): two
  // episodes of the mean policy, then it exits.
  EXPECT_EQ(runProgram({"rosrun", "quadruped_mpo", "policy_player", "_checkpoint:=" + live + "/checkpoint.bin",
                        "_episodes:=2", "__name:=test_policy_player"}),
            0);
  EXPECT_EQ(runFiles(live), live_before);
  EXPECT_EQ(runFiles(offline), offline_before);
  // A missing checkpoint is named (1), a missing option is a usage error (2).
  EXPECT_EQ(runProgram({"rosrun", "quadruped_mpo", "evaluate", "--checkpoint", testDir() + "/none/checkpoint.bin"}), 1);
  EXPECT_EQ(runProgram({"rosrun", "quadruped_mpo", "evaluate", "--episodes", "2"}), 2);
}

TEST(LearnerFromBag, ABadBagIsRefusedNamingIt) {
  const std::string not_a_bag = testDir() + "/not_a.bag";
  std::ofstream(not_a_bag) << "this is not a bag";
  EXPECT_EQ(runProgram({"rosrun", "quadruped_mpo", "train_from_bag", "--bag", not_a_bag, "--output-dir",
                        testDir() + "/bad", "--quiet"}),
            1);
  EXPECT_EQ(runProgram({"rosrun", "quadruped_mpo", "train_from_bag", "--output-dir", testDir() + "/bad"}), 2);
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
