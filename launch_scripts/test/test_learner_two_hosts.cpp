// The README's training graph across two hosts, on one machine: two network namespaces that the
// test makes (a veth pair between them, 10.213.7.1 and 10.213.7.2, nothing routed elsewhere) stand
// for host A (master, learner, symmetry node and sim 0: train.launch remote_sims:=simb) and host B
// (a sim only: sim.launch ns:=simb), each with ROS_IP its own address and ROS_MASTER_URI A's.
// The test's own node sits on host B. It checks that the remote sim's steps reach the learner and
// the learner's actions come back: every step of simb after its resets answers an action of the
// learner's (lockstep: the sim steps only on an action for its step), simb runs whole episodes
// whose seeds the learner chose, refuses nothing, and the learner counts its steps. The test
// stops every process it started by its pid and deletes its namespaces; it is skipped, saying why,
// where network namespaces cannot be made (not root, no CAP_SYS_ADMIN, no iproute2).
// A plain gtest, not a rostest: rostest would start its master outside the namespaces.
#include <gtest/gtest.h>

#include <quadruped_msgs/Action.h>
#include <quadruped_msgs/EnvStep.h>
#include <quadruped_msgs/RefusedActions.h>
#include <ros/ros.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "learner_test_helpers.h"
#include "two_hosts.h"

using namespace quadruped_launch_test;

namespace {

const int kEpisodeSteps = 50;
// Both sims share it; the learner starts only when both listen to its actions (see action_subscribers).
const int kBudget = 1500;

class LearnerTwoHosts : public TwoHosts {
 protected:
  LearnerTwoHosts() : TwoHosts("10.213.7", "quadruped") {}
};

TEST_F(LearnerTwoHosts, ARemoteSimsStepsReachTheLearnerAndItsActionsComeBack) {
  const std::string why = makeHosts();
  if (!why.empty()) GTEST_SKIP() << "network namespaces cannot be made here: " << why;

  // Host A: the master. The test's node joins host B: this process enters B's namespace (before
  // roscpp makes a thread or a socket) and talks to the master at A's address over the veth pair
  // only. Host B: the sim, as the README has it; heard here before the learner starts.
  const std::string started = startMasterAndSimB(
      "learner_two_hosts_watch", {"episode_steps:=" + std::to_string(kEpisodeSteps), "publish_rate:=10"});
  ASSERT_EQ(started, "") << logs();
  HostBWatch& watch = *watch_;

  // Host A: train.launch with simb as a remote sim (sim 0 heard here once it is up: see below); it ends when the budget is reached.
  const std::string out = dir_ + "/run";
  std::ofstream(dir_ + "/learner.yaml") << kTwoHostsLearnerSettings << "statistics_period: 0\n";
  const size_t train = onHost("train_a", ns_a_, address_a_,
                         {"roslaunch", "--wait", "quadruped_launch", "train.launch", "remote_sims:=simb",
                          "max_environment_steps:=" + std::to_string(kBudget), "episode_steps:=" + std::to_string(kEpisodeSteps),
                          "condition:=augmented", "publish_rate:=10", "config:=" + dir_ + "/learner.yaml",
                          "output_dir:=" + out});
  // The learner holds its start until the statistics have a listener: sim 0 is heard here first,
  // so that none of its steps goes by unheard. It also holds it until two listen to each sim's
  // actions: the sim and this test's watch. With one, the watch alone let it start before simb had
  // joined, and simb waited for a first action that had gone out before its subscription
  // connected, while sim 0 ran the whole budget in less than the 10 s before an answer is sent
  // again (simb 0 steps).
  ASSERT_TRUE(spinUntil([&] { return watch.hearsSim0(); }, 60.0)) << "sim 0 not heard on host B\n" << logs();
  StatisticsLog statistics;
  ASSERT_TRUE(spinUntil([&] { return fileExists(out + "/done"); }, 120.0)) << "the learner wrote no done marker\n" << logs();
  // The learner's last actions and simb's last steps still on their way.
  spinFor(1.0);

  // The graph: the learner on host A, the remote sim on host B (their addresses as ROS_IP).
  EXPECT_NE(nodeUri("/simb/sim").find("//" + address_b_ + ":"), std::string::npos) << nodeUri("/simb/sim");
  const std::map<std::string, std::string> done = readKeyValues(out + "/done");
  ASSERT_TRUE(done.count("environment_steps")) << readText(out + "/done");

  // simb's steps reached the learner and its actions came back: in lockstep every step after a
  // reset is the answer to an action the learner sent for the step before it, and every action
  // the learner sent answers a step simb published.
  ASSERT_FALSE(watch.steps.empty()) << logs();
  std::set<std::pair<uint64_t, uint32_t>> published, answered;
  int stepped = 0, episodes = 0;
  std::set<uint64_t> seeds;
  for (const auto& step : watch.steps) {
    published.insert({step->episode_id, step->step_index});
    if (step->step_index > 0) ++stepped;
    if (step->last) ++episodes;
    if (step->first) seeds.insert(step->seed);
  }
  for (const auto& action : watch.actions) {
    EXPECT_TRUE(published.count({action->episode_id, action->step_index}))
        << "an action for a step simb never published: episode " << action->episode_id << " step " << action->step_index;
    answered.insert({action->episode_id, action->step_index});
  }
  for (const auto& step : watch.steps) {
    if (step->step_index > 0) {
      EXPECT_TRUE(answered.count({step->episode_id, step->step_index - 1}))
          << "simb stepped to " << step->step_index << " of episode " << step->episode_id << " without the learner's action";
    }
  }
  EXPECT_GE(stepped, kEpisodeSteps) << "simb ran less than an episode";
  EXPECT_GE(episodes, 1) << "simb finished no episode";
  EXPECT_GE(seeds.size(), 1u);
  EXPECT_GT(watch.sim0_actions, 0) << "no action of the learner to sim 0 heard on host B";
  EXPECT_FALSE(statistics.all().empty()) << "no statistics of the learner heard on host B";
  ASSERT_TRUE(watch.refused) << "simb's refusal count not heard";
  EXPECT_EQ(watch.refused->count, 0u) << "simb refused actions";

  // The learner counted them: its env steps are sim 0's and simb's together (less the last step
  // of each that the learner, stopping at its budget, may not have waited for).
  const int steps = std::stoi(done.at("environment_steps"));
  std::printf("learner: %d env steps; heard on host B: simb %d steps (%d episodes), sim 0 %d steps\n", steps, stepped,
              episodes, watch.sim0_stepped);
  EXPECT_GE(steps, kBudget);
  EXPECT_LT(steps, kBudget + 2 * kEpisodeSteps);
  EXPECT_EQ(done.at("replay_size"), done.at("environment_steps"));
  EXPECT_LE(steps, stepped + watch.sim0_stepped);
  EXPECT_GE(steps, stepped + watch.sim0_stepped - 2);

  // train.launch ends on its own with the learner (required).
  EXPECT_TRUE(spinUntil([&] { return !processes_[train].running(); }, 60.0)) << logs();
}

}  // namespace
