// Drives a lockstep sim_node through a full episode with seeded actions and checks every step
// against quadruped_move_env run in this process with the same seed and actions: the node adds
// transport, not physics. Then the episode ends truncated at its last step and the next action
// starts the next episode of the seed sequence, later in sim time. The observation's layout, sent
// once and latched, names every value of a step.
#include <gtest/gtest.h>
#include <quadruped_msgs/ObservationLayout.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>

#include "quadruped_sim/move_env.h"
#include "quadruped_sim/seed_sequence.h"
#include "shell_command.h"
#include "sim_client.h"

using quadruped_launch_test::SimClient;
using quadruped_launch_test::differences;
using quadruped_launch_test::spinUntil;

namespace {

int param(const std::string& name, int fallback) {
  int value = fallback;
  ros::param::get("~" + name, value);
  return value;
}

}  // namespace

TEST(SimLockstep, FullEpisodeEqualsTheLibraryAndEndsTruncated) {
  const int sim_seed = param("sim_seed", 0);
  const int episode_steps = param("episode_steps", 1000);
  ros::NodeHandle nh;
  rosgraph_msgs::Clock::ConstPtr clock;
  sensor_msgs::JointState::ConstPtr joints;
  ros::Subscriber clock_sub = nh.subscribe<rosgraph_msgs::Clock>(
      "/clock", 10, [&](const rosgraph_msgs::Clock::ConstPtr& m) { clock = m; });
  ros::Subscriber joints_sub = nh.subscribe<sensor_msgs::JointState>(
      "joint_states", 10, [&](const sensor_msgs::JointState::ConstPtr& m) { joints = m; });

  SimClient sim;
  ASSERT_TRUE(sim.waitConnected()) << "no sim_node step on " << ros::names::resolve("step");
  ASSERT_EQ(sim.steps().size(), 1u);
  const quadruped_msgs::EnvStep first = sim.latest();
  EXPECT_TRUE(first.first);
  EXPECT_EQ(first.step_index, 0u);
  EXPECT_EQ(first.episode_id, 0u);
  EXPECT_EQ(first.seed, quadruped_sim::episodeSeed(sim_seed, 0));

  // The same environment in-process, fed what the sim is fed.
  quadruped_sim::MoveEnvConfig config;
  config.episode_steps = episode_steps;
  quadruped_sim::MoveEnv env(config);
  quadruped_sim::TimeStep expected = env.reset(first.seed);
  std::string why;
  EXPECT_EQ(differences(first, expected, &why), 0) << "first step: " << why;

  quadruped_sim::SeededActions actions(12345, quadruped_sim::MoveEnv::kActionSize, -1.0, 1.1);
  int mismatched_steps = 0;
  for (int t = 1; t <= episode_steps; ++t) {
    const std::vector<double> action = actions.next();
    ASSERT_TRUE(sim.stepWith(action)) << "no answer to the action for step " << t - 1;
    expected = env.step(action);
    const quadruped_msgs::EnvStep& got = sim.latest();
    ASSERT_EQ(got.step_index, static_cast<uint32_t>(t));
    ASSERT_EQ(got.episode_id, 0u);
    if (differences(got, expected, &why) != 0 && mismatched_steps++ == 0) {
      ADD_FAILURE() << "step " << t << ": " << why;
    }
    // Stamps advance by the 20 ms control step.
    const double dt = (got.header.stamp - sim.steps()[t - 1]->header.stamp).toSec();
    EXPECT_NEAR(dt, 0.02, 1e-6) << "step " << t;
    EXPECT_EQ(got.last, t == episode_steps) << "step " << t;
  }
  EXPECT_EQ(mismatched_steps, 0);
  const quadruped_msgs::EnvStep last = sim.latest();
  EXPECT_TRUE(last.last);
  EXPECT_TRUE(last.truncated);
  EXPECT_EQ(last.end_reason, "time_limit");
  EXPECT_EQ(last.discount, 1.0);

  // /clock and joint_states caught up with the last step: same time, the same hinge angles.
  ASSERT_TRUE(spinUntil([&] { return clock && clock->clock == last.header.stamp; }, 10.0)) << "/clock behind";
  ASSERT_TRUE(spinUntil([&] { return joints && joints->header.stamp == last.header.stamp; }, 10.0));
  ASSERT_EQ(joints->name.size(), 16u);
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(static_cast<float>(joints->position[i]), last.observation[i]) << joints->name[i];
    EXPECT_EQ(static_cast<float>(joints->velocity[i]), last.observation[16 + i]) << joints->name[i];
  }

  // Answering the last step starts the next episode of the seed sequence, later in sim time.
  ASSERT_TRUE(sim.stepWith(actions.next()));
  const quadruped_msgs::EnvStep next = sim.latest();
  EXPECT_TRUE(next.first);
  EXPECT_EQ(next.episode_id, 1u);
  EXPECT_EQ(next.step_index, 0u);
  EXPECT_EQ(next.seed, quadruped_sim::episodeSeed(sim_seed, 1));
  EXPECT_GT(next.header.stamp, last.header.stamp);
  EXPECT_EQ(differences(next, env.reset(next.seed), &why), 0) << "next episode's first step: " << why;
  EXPECT_EQ(sim.refused().count, 0u) << sim.refused().last_reason;
}

// After the episode above (a subscriber that comes late): the one latched layout message, each
// value's name as the library has it, the blocks' ranges, and readable with rostopic echo.
TEST(SimLockstep, ObservationLayoutIsLatchedWithEveryName) {
  ros::NodeHandle nh;
  std::vector<quadruped_msgs::ObservationLayout::ConstPtr> received;
  ros::Subscriber sub = nh.subscribe<quadruped_msgs::ObservationLayout>(
      "observation_layout", 10, [&](const quadruped_msgs::ObservationLayout::ConstPtr& m) { received.push_back(m); });
  ASSERT_TRUE(spinUntil([&] { return !received.empty(); }, 30.0)) << "no latched " << sub.getTopic();
  quadruped_launch_test::spinFor(1.0);
  ASSERT_EQ(received.size(), 1u) << "sent more than once";
  const quadruped_msgs::ObservationLayout& got = *received.front();

  const quadruped_sim::MoveEnv env{quadruped_sim::MoveEnvConfig()};
  ASSERT_EQ(got.names.size(), env.layout().size());
  for (size_t i = 0; i < got.names.size(); ++i) {
    EXPECT_EQ(got.names[i], quadruped_sim::entryName(env.layout()[i])) << "value " << i;
  }
  EXPECT_EQ(got.names[47], "torso_upright/torso/scalar/0");
  const std::vector<std::string> blocks = {"egocentric_state", "torso_velocity", "torso_upright", "imu", "force_torque"};
  EXPECT_EQ(got.blocks, blocks);
  EXPECT_EQ(got.block_begin, (std::vector<uint32_t>{0, 44, 47, 48, 54}));
  EXPECT_EQ(got.block_end, (std::vector<uint32_t>{44, 47, 48, 54, 78}));

  const quadruped_launch_test::ShellResult echo = quadruped_launch_test::runShell(
      "timeout 30 rostopic echo -n 1 " + sub.getTopic());
  EXPECT_EQ(echo.status, 0) << echo.output;
  EXPECT_NE(echo.output.find("egocentric_state/yaw_front_left/angle/0"), std::string::npos) << echo.output;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_lockstep_episode");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
