// record.launch during a lockstep run: the bag, read back with the rosbag C++ API, holds every
// step in order with none missing (and the same as was received live), every action, and the
// robot topics and /clock of each step (what a replay in rviz needs).
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "quadruped_sim/seed_sequence.h"
#include "node_api.h"
#include "sim_client.h"

using quadruped_launch_test::shutdownNode;
using quadruped_launch_test::SimClient;
using quadruped_launch_test::spinFor;
using quadruped_launch_test::spinUntil;

namespace {

bool exists(const std::string& path) { return std::ifstream(path).good(); }

}  // namespace

TEST(SimRecord, BagHoldsEveryStepInOrder) {
  ros::NodeHandle pnh("~");
  std::string bag_path, recorder = "record";
  int steps = 200;
  ASSERT_TRUE(pnh.getParam("bag", bag_path)) << "~bag not set";
  pnh.getParam("recorder", recorder);
  pnh.getParam("steps", steps);
  std::remove(bag_path.c_str());

  // The sim holds its first step until we and the recorder listen; we answer once the recorder
  // listens to our actions too.
  SimClient sim;
  ASSERT_TRUE(sim.waitConnected(2)) << "the sim and the recorder did not connect; action subscribers: "
                                    << sim.actionSubscribers();
  ASSERT_EQ(sim.latest().step_index, 0u);
  // rosbag record queues 100 messages per topic and nothing tells a lockstep driver that it fell
  // behind: give it time to settle, then step at most 250 times a second (the limit a driver
  // for recording sets with ~max_rate), which leaves it 0.4 s of slack on a busy machine.
  spinFor(0.5);
  quadruped_sim::SeededActions actions(5, quadruped_sim::MoveEnv::kActionSize);
  for (int t = 0; t < steps; ++t) {
    ASSERT_TRUE(sim.stepWith(actions.next())) << "step " << t;
    spinFor(0.004);
  }
  ASSERT_EQ(sim.steps().size(), static_cast<size_t>(steps + 1));

  // Let the recorder take the last messages off the wire, then stop it: it closes the bag.
  spinFor(1.0);
  std::string why;
  ASSERT_TRUE(shutdownNode(ros::names::resolve(recorder), "test_sim_record is done", &why)) << why;
  ASSERT_TRUE(spinUntil([&] { return exists(bag_path) && !exists(bag_path + ".active"); }, 30.0))
      << "no closed bag at " << bag_path;

  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  const std::string step_topic = ros::names::resolve("step");
  const std::string action_topic = ros::names::resolve("action");
  const std::string joints_topic = ros::names::resolve("joint_states");
  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{step_topic, action_topic, joints_topic, "/tf", "/clock"}));
  std::vector<quadruped_msgs::EnvStep::ConstPtr> recorded;
  std::vector<quadruped_msgs::Action::ConstPtr> recorded_actions;
  std::vector<ros::Time> joint_stamps;
  size_t torso_transforms = 0;
  std::vector<ros::Time> clocks;
  for (const rosbag::MessageInstance& m : view) {
    if (m.getTopic() == step_topic) recorded.push_back(m.instantiate<quadruped_msgs::EnvStep>());
    if (m.getTopic() == action_topic) recorded_actions.push_back(m.instantiate<quadruped_msgs::Action>());
    if (m.getTopic() == joints_topic) joint_stamps.push_back(m.instantiate<sensor_msgs::JointState>()->header.stamp);
    if (m.getTopic() == "/clock") clocks.push_back(m.instantiate<rosgraph_msgs::Clock>()->clock);
    if (m.getTopic() == "/tf") {
      // The message held while its transforms are read (a temporary's member would dangle).
      const tf2_msgs::TFMessage::ConstPtr tf = m.instantiate<tf2_msgs::TFMessage>();
      for (const auto& t : tf->transforms) {
        torso_transforms += t.header.frame_id == "odom" && t.child_frame_id == "base_link";
      }
    }
  }
  bag.close();

  // Every step, in order, none missing, none twice, each the one received live.
  ASSERT_EQ(recorded.size(), sim.steps().size());
  for (size_t i = 0; i < recorded.size(); ++i) {
    ASSERT_TRUE(recorded[i]) << "message " << i << " is not an EnvStep";
    EXPECT_EQ(recorded[i]->step_index, i) << "message " << i;
    EXPECT_EQ(recorded[i]->episode_id, 0u);
    EXPECT_EQ(recorded[i]->header.stamp, sim.steps()[i]->header.stamp) << "message " << i;
    EXPECT_EQ(recorded[i]->observation, sim.steps()[i]->observation) << "message " << i;
    EXPECT_EQ(recorded[i]->reward, sim.steps()[i]->reward) << "message " << i;
  }
  // Every action, answering steps 0 .. steps-1 in order.
  ASSERT_EQ(recorded_actions.size(), static_cast<size_t>(steps));
  for (size_t i = 0; i < recorded_actions.size(); ++i) EXPECT_EQ(recorded_actions[i]->step_index, i);
  // The robot topics of every step.
  ASSERT_EQ(joint_stamps.size(), recorded.size());
  for (size_t i = 0; i < joint_stamps.size(); ++i) EXPECT_EQ(joint_stamps[i], recorded[i]->header.stamp);
  EXPECT_EQ(torso_transforms, recorded.size());
  // /clock at every step's time (rosbag play publishes it, for viewers on use_sim_time).
  for (const auto& step : recorded) {
    EXPECT_NE(std::find(clocks.begin(), clocks.end(), step->header.stamp), clocks.end())
        << "no /clock at step " << step->step_index;
  }
  std::remove(bag_path.c_str());
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_record");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
