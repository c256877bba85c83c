// rostest (learner_by_hand.test): a user drives the sim by hand while a lockstep training runs.
// Commands on /command (as `rostopic pub -r 50 /command ...` sends them) are refused by the sim,
// which a learner drives, and counted as such; calls of the step service do reach steps, with
// actions that are not the learner's. Afterwards every transition of the learner's replay (its
// checkpoint) starts at an observation that the sim left with exactly the transition's action
// (the sim's applied_action on the step after it, from the learner's own bag); the learner counted
// the steps it did not store (done, statistics); train_from_bag on the bag builds the same replay.
#include <gtest/gtest.h>
#include <quadruped_msgs/Action.h>
#include <quadruped_msgs/EnvStep.h>
#include <quadruped_msgs/RefusedActions.h>
#include <quadruped_msgs/Step.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_msgs/Float64MultiArray.h>
#include <sys/wait.h>

#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "learner_test_helpers.h"
#include "quadruped_mpo/agent/agent.h"
#include "quadruped_symmetry/move_mirror.h"

using namespace quadruped_launch_test;

namespace {

std::string key(const Eigen::VectorXf& observation) {
  return std::string(reinterpret_cast<const char*>(observation.data()), observation.size() * sizeof(float));
}

std::string key(const std::vector<float>& observation) {
  return std::string(reinterpret_cast<const char*>(observation.data()), observation.size() * sizeof(float));
}

// What the bag says of the run: for each observation the learner handled, the action the sim
// applied to leave it (the applied_action of the step after it), and the steps the sim reached
// with another action than the learner's answer to the step before.
struct Applied {
  std::map<std::string, std::vector<std::vector<double>>> after;  // observation -> actions applied after it
  int steps = 0;
  int foreign = 0;
  int by_command = 0;
  int by_step_service = 0;
};

Applied readBag(const std::string& path) {
  Applied applied;
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  std::map<std::tuple<std::uint64_t, std::uint64_t, std::uint32_t>, std::vector<double>> answers;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery("/action"))) {
    const auto a = m.instantiate<quadruped_msgs::Action>();
    if (a) answers[{0, a->episode_id, a->step_index}] = a->action;
  }
  quadruped_msgs::EnvStep::ConstPtr previous;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery("/step"))) {
    const auto step = m.instantiate<quadruped_msgs::EnvStep>();
    if (!step) continue;
    ++applied.steps;
    if (!step->first && previous && previous->episode_id == step->episode_id &&
        previous->step_index + 1 == step->step_index) {
      applied.after[key(previous->observation)].push_back(step->applied_action);
      const auto answer = answers.find({0, previous->episode_id, previous->step_index});
      const bool own = step->applied_by == quadruped_msgs::EnvStep::APPLIED_ACTION && answer != answers.end() &&
                       step->applied_step_index == previous->step_index && step->applied_action == answer->second;
      if (!own) ++applied.foreign;
      if (step->applied_by == quadruped_msgs::EnvStep::APPLIED_COMMAND) ++applied.by_command;
      if (step->applied_by == quadruped_msgs::EnvStep::APPLIED_STEP) ++applied.by_step_service;
    }
    previous = step;
  }
  return applied;
}

}  // namespace

TEST(LearnerByHand, NoStoredTransitionHoldsAnActionTheSimDidNotApply) {
  ros::NodeHandle nh;
  StatisticsLog statistics;
  ros::Publisher command = nh.advertise<std_msgs::Float64MultiArray>("/command", 10);
  ros::ServiceClient step = nh.serviceClient<quadruped_msgs::Step>("/step");
  quadruped_msgs::RefusedActions::ConstPtr refused;
  ros::Subscriber refused_sub = nh.subscribe<quadruped_msgs::RefusedActions>(
      "/refused_actions", 10, [&](const quadruped_msgs::RefusedActions::ConstPtr& m) { refused = m; });
  ASSERT_TRUE(spinUntil([&] { return command.getNumSubscribers() > 0 && step.exists(); }, 60.0))
      << "the sim does not listen to /command";
  ASSERT_TRUE(spinUntil([&] { return !statistics.all().empty(); }, 60.0)) << "the learner did not start";

  // By hand while it trains: a command every 20 ms, a step call every 0.2 s.
  std_msgs::Float64MultiArray by_hand;
  by_hand.data.assign(12, 0.375);
  const std::string done = testDir() + "/live/" + quadruped_mpo::RunFiles::kDone;
  int commands = 0, step_calls = 0, accepted_calls = 0;
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(240.0);
  while (!fileExists(done) && ros::WallTime::now() < end && ros::ok()) {
    command.publish(by_hand);
    ++commands;
    if (commands % 10 == 0) {
      quadruped_msgs::Step call;
      call.request.action.assign(12, -0.25);
      ++step_calls;
      if (step.call(call) && call.response.accepted) ++accepted_calls;
    }
    spinFor(0.02);
  }
  ASSERT_TRUE(fileExists(done)) << "the learner did not finish";
  spinFor(1.0);  // the last statistics and refusal counts
  std::cout << commands << " commands, " << step_calls << " step calls (" << accepted_calls << " accepted)\n";
  ASSERT_GE(accepted_calls, 3) << "the training ended before the step calls began: raise the .test's steps";

  // The sim refused the commands, naming why.
  ASSERT_TRUE(refused);
  EXPECT_GT(refused->driven, 0u);
  EXPECT_NE(refused->last_reason.find("drive"), std::string::npos) << refused->last_reason;

  // What the sim applied after each observation, from the learner's bag.
  const Applied applied = readBag(testDir() + "/training.bag");
  std::cout << applied.steps << " steps in the bag, " << applied.foreign << " reached by another action than the "
            << "learner's (" << applied.by_command << " by command, " << applied.by_step_service << " by step call)\n";
  EXPECT_GT(applied.by_step_service, 0);

  // Every stored transition's action is the one applied after its observation.
  const auto agent = loadAgent(testDir() + "/live/checkpoint.bin");
  ASSERT_GT(agent->replaySize(), 0);
  int unmatched = 0, wrong = 0;
  for (std::int64_t i = 0; i < agent->replaySize(); ++i) {
    const quadruped_mpo::Transition t = agent->replay().at(i);
    const auto found = applied.after.find(key(t.observation));
    if (found == applied.after.end()) {
      if (unmatched++ == 0) ADD_FAILURE() << "transition " << i << " starts at an observation the bag does not have";
      continue;
    }
    bool any = false;
    for (const std::vector<double>& a : found->second) {
      Eigen::VectorXf as_applied(static_cast<int>(a.size()));
      for (std::size_t j = 0; j < a.size(); ++j) as_applied(static_cast<int>(j)) = static_cast<float>(a[j]);
      any = any || as_applied == t.action;
    }
    if (!any && wrong++ == 0) {
      ADD_FAILURE() << "transition " << i << " holds an action the sim did not apply after its observation";
    }
  }
  EXPECT_EQ(unmatched, 0);
  EXPECT_EQ(wrong, 0) << "of " << agent->replaySize() << " transitions";

  // The learner counted the steps it did not store: done, its statistics.
  const auto live_done = readKeyValues(done);
  EXPECT_EQ(std::stoll(live_done.at("foreign_steps")), applied.foreign);
  EXPECT_EQ(agent->foreignSteps(), applied.foreign);
  EXPECT_GT(agent->foreignSteps(), 0);
  ASSERT_FALSE(statistics.all().empty());
  EXPECT_EQ(static_cast<long long>(statistics.all().back().foreign_steps), applied.foreign);
  // One training step per stored transition, the foreign ones aside.
  EXPECT_EQ(agent->replaySize(), agent->environmentSteps());

  // Offline from the bag: the same replay, transition by transition.
  const std::string offline = testDir() + "/offline";
  ASSERT_EQ(runProgram({"rosrun", "quadruped_mpo", "train_from_bag", "--bag", testDir() + "/training.bag", "--output-dir",
                        offline, "--quiet"}),
            0);
  const auto from_bag = loadAgent(offline + "/checkpoint.bin");
  ASSERT_EQ(from_bag->replaySize(), agent->replaySize());
  int differing = 0;
  for (std::int64_t i = 0; i < agent->replaySize(); ++i) {
    const quadruped_mpo::Transition a = agent->replay().at(i), b = from_bag->replay().at(i);
    const bool same = a.observation == b.observation && a.action == b.action && a.reward == b.reward &&
                      a.discount == b.discount && a.next_observation == b.next_observation;
    if (!same && differing++ == 0) ADD_FAILURE() << "transition " << i << " differs";
  }
  EXPECT_EQ(differing, 0);
  EXPECT_EQ(from_bag->foreignSteps(), agent->foreignSteps());
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_learner_by_hand");
  ros::NodeHandle nh;
  const int result = RUN_ALL_TESTS();
  if (result == 0) removeRunDirectory();
  return result;
}
