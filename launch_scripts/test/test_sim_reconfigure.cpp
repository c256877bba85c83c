// The sim's live settings (sim_reconfigure.test), changed as a user does: rosrun dynamic_reconfigure
// dynparam set. pace and publish_rate take effect at once; episode_steps from the next episode on,
// and it is refused, with a warning naming it, while a node drives the sim by Action.
#include <gtest/gtest.h>

#include <quadruped_msgs/EnvStep.h>
#include <quadruped_msgs/Reset.h>
#include <quadruped_msgs/Step.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/JointState.h>

#include <string>
#include <vector>

#include "shell_command.h"
#include "sim_client.h"

namespace {

using quadruped_launch_test::runShell;
using quadruped_launch_test::ShellResult;
using quadruped_launch_test::spinFor;
using quadruped_launch_test::spinUntil;

ShellResult dynparam(const std::string& arguments) {
  return runShell("timeout 60 rosrun dynamic_reconfigure dynparam " + arguments);
}

// The steps of one sim, without publishing an Action (the sim would count as driven).
class StepLog {
 public:
  explicit StepLog(const std::string& ns) : nh_(ns) {
    sub_ = nh_.subscribe<quadruped_msgs::EnvStep>("step", 5000, [this](const quadruped_msgs::EnvStep::ConstPtr& m) {
      steps.push_back(m);
    });
  }
  std::vector<quadruped_msgs::EnvStep::ConstPtr> steps;

 private:
  ros::NodeHandle nh_;
  ros::Subscriber sub_;
};

TEST(SimReconfigure, PaceChangesAtOnce) {
  StepLog log("");
  ASSERT_TRUE(spinUntil([&] { return !log.steps.empty(); }, 30.0)) << "no step from the paced sim";
  const ShellResult set = dynparam("set /sim pace 200");
  ASSERT_EQ(set.status, 0) << set.output;
  // At 0.05 steps per second these 30 steps would take 10 minutes.
  const size_t before = log.steps.size();
  EXPECT_TRUE(spinUntil([&] { return log.steps.size() >= before + 30; }, 60.0))
      << "only " << log.steps.size() - before << " steps after pace 200";
  const ShellResult get = dynparam("get /sim");
  EXPECT_NE(get.output.find("'pace': 200.0"), std::string::npos) << get.output;
}

TEST(SimReconfigure, PublishRateAtOnceEpisodeStepsFromTheNextEpisode) {
  ros::NodeHandle nh;
  StepLog log("ls");
  std::vector<ros::Time> joint_stamps;
  ros::Subscriber joints = nh.subscribe<sensor_msgs::JointState>(
      "/ls/joint_states", 100, [&](const sensor_msgs::JointState::ConstPtr& m) { joint_stamps.push_back(m->header.stamp); });
  ros::ServiceClient step = nh.serviceClient<quadruped_msgs::Step>("/ls/step");
  ros::ServiceClient reset = nh.serviceClient<quadruped_msgs::Reset>("/ls/reset");
  ASSERT_TRUE(step.waitForExistence(ros::Duration(30.0)));
  ASSERT_TRUE(reset.waitForExistence(ros::Duration(30.0)));
  ASSERT_TRUE(spinUntil([&] { return joints.getNumPublishers() > 0 && !log.steps.empty(); }, 30.0));
  spinFor(0.5);
  const auto stepOnce = [&] {
    quadruped_msgs::Step call;
    call.request.action.assign(12, 0.1);
    return step.call(call) && call.response.accepted;
  };
  const auto resetEpisode = [&] {
    quadruped_msgs::Reset call;
    return reset.call(call);
  };

  // publish_rate 0 (the start value): joint_states at every step. 0.01 Hz: none for 100 s.
  ASSERT_TRUE(stepOnce());
  ASSERT_TRUE(spinUntil([&] { return !joint_stamps.empty(); }, 10.0)) << "no joint_states at a step";
  ShellResult r = dynparam("set /ls/sim publish_rate 0.01");
  ASSERT_EQ(r.status, 0) << r.output;
  spinFor(0.5);
  const size_t slow = joint_stamps.size();
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(stepOnce());
  spinFor(1.0);
  EXPECT_EQ(joint_stamps.size(), slow) << "joint_states kept coming at every step";
  r = dynparam("set /ls/sim publish_rate 0");
  ASSERT_EQ(r.status, 0) << r.output;
  const size_t fast = joint_stamps.size();
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(stepOnce());
  EXPECT_TRUE(spinUntil([&] { return joint_stamps.size() >= fast + 3; }, 10.0)) << "no joint_states for each step";

  // episode_steps 5: the running episode keeps its 1000 steps, the next one has 5.
  r = dynparam("set /ls/sim episode_steps 5");
  ASSERT_EQ(r.status, 0) << r.output;
  for (int k = 0; k < 6; ++k) ASSERT_TRUE(stepOnce());
  ASSERT_TRUE(spinUntil([&] { return log.steps.back()->step_index >= 20u; }, 10.0));
  EXPECT_FALSE(log.steps.back()->last) << "the running episode ended early";
  ASSERT_TRUE(resetEpisode());
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(stepOnce());
  ASSERT_TRUE(spinUntil([&] { return log.steps.back()->step_index == 5u; }, 10.0));
  EXPECT_TRUE(log.steps.back()->last);
  EXPECT_TRUE(log.steps.back()->truncated);
  EXPECT_EQ(log.steps.back()->end_reason, "time_limit");
  const ShellResult get = dynparam("get /ls/sim");
  EXPECT_NE(get.output.find("'episode_steps': 5"), std::string::npos) << get.output;
}

TEST(SimReconfigure, EpisodeStepsIsRefusedWhileActionsDriveTheSim) {
  ros::NodeHandle nh;
  std::vector<rosgraph_msgs::Log> warnings;
  ros::Subscriber rosout = nh.subscribe<rosgraph_msgs::Log>("/rosout", 1000, [&](const rosgraph_msgs::Log::ConstPtr& m) {
    if (m->name == "/ls/sim" && m->level >= rosgraph_msgs::Log::WARN) warnings.push_back(*m);
  });
  // A node that publishes Actions to the sim (as a learner does).
  quadruped_launch_test::SimClient driver("ls");
  ASSERT_TRUE(driver.waitConnected());
  ASSERT_TRUE(spinUntil([&] { return rosout.getNumPublishers() > 0; }, 30.0));
  spinFor(1.0);
  const ShellResult set = dynparam("set /ls/sim episode_steps 7");
  ASSERT_EQ(set.status, 0) << set.output;
  const ShellResult get = dynparam("get /ls/sim");
  EXPECT_NE(get.output.find("'episode_steps': 5"), std::string::npos) << "not refused:\n" << get.output;
  EXPECT_TRUE(spinUntil(
      [&] {
        for (const auto& w : warnings) {
          if (w.msg.find("refused ~episode_steps = 7") != std::string::npos &&
              w.msg.find("drive this sim by Action") != std::string::npos) {
            return true;
          }
        }
        return false;
      },
      10.0))
      << "no warning saying why";
  // The episodes keep their 5 steps: the driver answers a new episode to its end.
  ros::ServiceClient reset = nh.serviceClient<quadruped_msgs::Reset>("/ls/reset");
  quadruped_msgs::Reset call;
  ASSERT_TRUE(reset.call(call));
  ASSERT_TRUE(spinUntil([&] { return driver.latest().first; }, 10.0));
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(driver.stepWith(std::vector<double>(12, 0.0))) << "step " << k;
  EXPECT_EQ(driver.latest().step_index, 5u);
  EXPECT_TRUE(driver.latest().last);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_reconfigure");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
