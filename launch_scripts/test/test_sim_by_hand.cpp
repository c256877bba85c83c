// The sim by hand (sim_by_hand.test): what a user at a shell does with the suite's messages and
// services — rostopic pub and rosservice call on each, which needs the Python message modules of
// quadruped_msgs, std_srvs and nav_msgs — and that it does what it says: a command moves the
// paced robot and answers a lockstep step exactly as the library would, a paused or waiting sim
// keeps /clock, joint_states and tf coming for a viewer that starts late, the odometry is the
// torso's ground truth, and bad parameters end a node at start-up naming them.
#include <gtest/gtest.h>

#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <quadruped_msgs/Action.h>
#include <quadruped_msgs/EnvStep.h>
#include <quadruped_msgs/LearnerStatistics.h>
#include <quadruped_msgs/MirrorMap.h>
#include <quadruped_msgs/RefusedActions.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "quadruped_sim/move_env.h"
#include "shell_command.h"
#include "sim_client.h"

namespace {

using quadruped_launch_test::differences;
using quadruped_launch_test::runShell;
using quadruped_launch_test::ShellResult;
using quadruped_launch_test::SimClient;
using quadruped_launch_test::spinUntil;

// "[a, b, ...]" for the YAML of rostopic pub / rosservice call.
std::string yamlList(const std::vector<double>& values) {
  std::ostringstream out;
  out.precision(17);
  out << "[";
  for (size_t i = 0; i < values.size(); ++i) out << (i ? ", " : "") << values[i];
  return out.str() + "]";
}

// A command line run in the background of the test's spinning (rostopic pub -1 waits 3 s).
ShellResult shell(const std::string& command) { return runShell("timeout 60 " + command); }

std::vector<int> activationEntries(const quadruped_sim::MoveEnv& env) {
  std::vector<int> entries;
  for (size_t i = 0; i < env.layout().size(); ++i) {
    if (env.layout()[i].kind == quadruped_sim::EntryKind::kActivation) entries.push_back(static_cast<int>(i));
  }
  return entries;
}

TEST(SimByHand, ACommandMovesThePacedRobot) {
  SimClient sim;
  ASSERT_TRUE(sim.waitConnected());
  quadruped_sim::MoveEnvConfig config;
  config.action_space = quadruped_sim::ActionSpace::kRaw;
  const quadruped_sim::MoveEnv env(config);
  const std::vector<int> activations = activationEntries(env);
  ASSERT_EQ(activations.size(), 12u);
  // Held: zero controls, so every activation stays at zero.
  ASSERT_TRUE(sim.waitForSteps(sim.steps().size() + 5));
  for (int i : activations) EXPECT_EQ(sim.latest().observation[i], 0.0f) << "entry " << i;
  EXPECT_EQ(sim.latest().applied_by, quadruped_msgs::EnvStep::APPLIED_NONE);

  // 0.5 is inside every control range: the filtered actuators settle there.
  const ShellResult pub = shell(
      "rostopic pub -1 /command std_msgs/Float64MultiArray \"data: " + yamlList(std::vector<double>(12, 0.5)) + "\"");
  ASSERT_EQ(pub.status, 0) << pub.output;
  const auto settled = [&] {
    for (int i : activations) {
      if (std::fabs(sim.latest().observation[i] - 0.5f) > 0.02f) return false;
    }
    return true;
  };
  EXPECT_TRUE(spinUntil(settled, 60.0)) << "the activations did not follow the command";
  EXPECT_EQ(sim.latest().applied_by, quadruped_msgs::EnvStep::APPLIED_COMMAND);
  EXPECT_EQ(sim.latest().applied_action, std::vector<double>(12, 0.5));
  EXPECT_EQ(sim.refused().count, 0u) << sim.refused().last_reason;

  // A command of the wrong length is refused, counted and named.
  const ShellResult bad = shell("rostopic pub -1 /command std_msgs/Float64MultiArray \"data: [1.0, 2.0]\"");
  ASSERT_EQ(bad.status, 0) << bad.output;
  ASSERT_TRUE(sim.waitForRefused(1, 30.0));
  EXPECT_EQ(sim.refused().wrong_size, 1u);
  EXPECT_NE(sim.refused().last_reason.find("action has 2 values, expected 12"), std::string::npos)
      << sim.refused().last_reason;
}

TEST(SimByHand, LockstepAnswersFromTheShellEqualTheLibrary) {
  SimClient sim("ls");
  ASSERT_TRUE(sim.waitConnected());
  quadruped_sim::MoveEnv env{quadruped_sim::MoveEnvConfig()};
  std::string why;

  // rosservice call reset with a seed: the new episode's first step is the library's reset.
  const ShellResult reset = shell("rosservice call /ls/reset \"{use_seed: true, seed: 7}\"");
  ASSERT_EQ(reset.status, 0) << reset.output;
  EXPECT_NE(reset.output.find("seed: 7"), std::string::npos) << reset.output;
  ASSERT_TRUE(spinUntil([&] { return sim.latest().seed == 7u && sim.latest().first; }, 30.0));
  quadruped_sim::TimeStep expected = env.reset(7);
  EXPECT_EQ(differences(sim.latest(), expected, &why), 0) << why;
  const uint64_t episode = sim.latest().episode_id;

  // A plain command answers the waiting step.
  const std::vector<double> a1(12, 0.25);
  size_t before = sim.steps().size();
  ShellResult r = shell("rostopic pub -1 /ls/command std_msgs/Float64MultiArray \"data: " + yamlList(a1) + "\"");
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_TRUE(sim.waitForSteps(before + 1, 30.0));
  expected = env.step(a1);
  EXPECT_EQ(sim.latest().step_index, 1u);
  EXPECT_EQ(differences(sim.latest(), expected, &why), 0) << why;
  // Each step says what reached it: here the command.
  EXPECT_EQ(sim.latest().applied_by, quadruped_msgs::EnvStep::APPLIED_COMMAND);
  EXPECT_EQ(sim.latest().applied_action, a1);

  // rosservice call step.
  const std::vector<double> a2(12, -0.5);
  r = shell("rosservice call /ls/step \"action: " + yamlList(a2) + "\"");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("accepted: True"), std::string::npos) << r.output;
  ASSERT_TRUE(spinUntil([&] { return sim.latest().step_index == 2u; }, 30.0));
  expected = env.step(a2);
  EXPECT_EQ(differences(sim.latest(), expected, &why), 0) << why;
  EXPECT_EQ(sim.latest().applied_by, quadruped_msgs::EnvStep::APPLIED_STEP);
  EXPECT_EQ(sim.latest().applied_action, a2);

  // rostopic pub of a quadruped_msgs/Action answering the step by its ids.
  const std::vector<double> a3(12, 0.75);
  before = sim.steps().size();
  std::ostringstream action;
  action << "rostopic pub -1 /ls/action quadruped_msgs/Action \"{episode_id: " << episode
         << ", step_index: 2, action: " << yamlList(a3) << "}\"";
  r = shell(action.str());
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_TRUE(sim.waitForSteps(before + 1, 30.0));
  expected = env.step(a3);
  EXPECT_EQ(sim.latest().step_index, 3u);
  EXPECT_EQ(differences(sim.latest(), expected, &why), 0) << why;
  EXPECT_EQ(sim.latest().applied_by, quadruped_msgs::EnvStep::APPLIED_ACTION);
  EXPECT_EQ(sim.latest().applied_step_index, 2u);
  EXPECT_EQ(sim.latest().applied_action, a3);
  EXPECT_EQ(sim.refused().count, 0u) << sim.refused().last_reason;

  // Now Actions drive the sim (this test still publishes them): a command is refused, by name.
  before = sim.steps().size();
  r = shell("rostopic pub -1 /ls/command std_msgs/Float64MultiArray \"data: " + yamlList(a1) + "\"");
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_TRUE(sim.waitForRefused(1, 30.0)) << "the command was not refused";
  EXPECT_EQ(sim.refused().driven, 1u);
  EXPECT_NE(sim.refused().last_reason.find("while Actions drive this sim"), std::string::npos)
      << sim.refused().last_reason;
  quadruped_launch_test::spinFor(0.5);
  EXPECT_EQ(sim.steps().size(), before) << "a refused command stepped the sim";
}

TEST(SimByHand, AWaitingLockstepSimStaysVisibleToALateViewer) {
  ros::NodeHandle nh;
  SimClient sim("ls");
  ASSERT_TRUE(sim.waitConnected());
  const ros::Time last_step = sim.latest().header.stamp;
  // Subscribed after the sim's last step: the state comes again, later stamps each time.
  std::vector<ros::Time> stamps;
  ros::Subscriber joints = nh.subscribe<sensor_msgs::JointState>(
      "/ls/joint_states", 10, [&](const sensor_msgs::JointState::ConstPtr& m) { stamps.push_back(m->header.stamp); });
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  ASSERT_TRUE(spinUntil([&] { return stamps.size() >= 3; }, 30.0)) << "no joint_states while waiting";
  EXPECT_GT(stamps[0], last_step);
  EXPECT_GT(stamps[1], stamps[0]);
  EXPECT_GT(stamps[2], stamps[1]);
  EXPECT_TRUE(spinUntil([&] { return buffer.canTransform("odom", "ls/base_link", ros::Time(0)); }, 30.0))
      << "a late tf listener got no odom -> ls/base_link";
  EXPECT_EQ(sim.latest().header.stamp, last_step) << "the sim stepped without an action";
}

TEST(SimByHand, APausedSimStopsTheClockAndAViewerThatComesLateStillGetsTheRobot) {
  ros::NodeHandle nh;
  SimClient sim;
  ASSERT_TRUE(sim.waitConnected());
  ShellResult r = shell("rosservice call /pause");
  ASSERT_EQ(r.status, 0) << r.output;
  // The step taken while the service answered is the last one.
  quadruped_launch_test::spinFor(0.5);  // steps already on their way
  const size_t steps = sim.steps().size();
  const ros::Time last_step = sim.latest().header.stamp;
  // /clock goes on being published (late use_sim_time nodes get the time), standing at the last step.
  std::vector<ros::Time> clocks;
  ros::Subscriber clock = nh.subscribe<rosgraph_msgs::Clock>(
      "/clock", 10, [&](const rosgraph_msgs::Clock::ConstPtr& m) { clocks.push_back(m->clock); });
  ASSERT_TRUE(spinUntil([&] { return clocks.size() >= 4; }, 30.0)) << "no /clock while paused";
  for (const ros::Time& c : clocks) EXPECT_EQ(c, last_step) << "the clock moved while paused";
  // A viewer that starts now: tf of the whole robot (odom -> base_link, and the URDF's moving
  // joints, which no robot_state_publisher sends here; one would send the fixed base_link -> torso
  // on /tf_static, latched) and the joint states, at the paused step's stamp.
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  std::vector<ros::Time> joint_stamps;
  ros::Subscriber joints = nh.subscribe<sensor_msgs::JointState>(
      "/joint_states", 10, [&](const sensor_msgs::JointState::ConstPtr& m) { joint_stamps.push_back(m->header.stamp); });
  EXPECT_TRUE(spinUntil([&] { return buffer.canTransform("odom", "base_link", ros::Time(0)); }, 30.0))
      << "a late tf listener got no odom -> base_link while paused";
  for (const char* frame : {"hip_front_left", "thigh_back_right", "knee_front_right", "ankle_back_left"}) {
    EXPECT_TRUE(spinUntil([&] { return buffer.canTransform("torso", frame, ros::Time(0)); }, 30.0))
        << "a late tf listener got no torso -> " << frame << " while paused";
  }
  if (buffer.canTransform("torso", "ankle_back_left", ros::Time(0)) && buffer.canTransform("odom", "base_link", ros::Time(0))) {
    EXPECT_EQ(buffer.lookupTransform("odom", "base_link", ros::Time(0)).header.stamp, last_step);
    EXPECT_EQ(buffer.lookupTransform("torso", "ankle_back_left", ros::Time(0)).header.stamp, last_step);
  }
  ASSERT_TRUE(spinUntil([&] { return !joint_stamps.empty(); }, 30.0)) << "a late joint_states subscriber got nothing";
  EXPECT_EQ(joint_stamps.front(), last_step);
  // Nothing is sent again to those already listening (tf would refuse a repeated stamp).
  quadruped_launch_test::spinFor(1.0);
  EXPECT_EQ(joint_stamps.size(), 1u) << "joint_states repeated while paused";
  EXPECT_EQ(sim.steps().size(), steps) << "a paused sim stepped";
  EXPECT_EQ(clocks.back(), last_step);

  r = shell("rosservice call /unpause");
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_TRUE(sim.waitForSteps(steps + 3, 30.0)) << "no steps after unpause";
  EXPECT_GT(sim.latest().header.stamp, last_step) << "time went back after the pause";
  EXPECT_GT(joint_stamps.back(), last_step) << "no joint_states after unpause";
}

TEST(SimByHand, WithClockRunsWhilePausedAPausedSimMovesItsClockOn) {
  // The lockstep sim runs with ~clock_runs_while_paused: paused, its robot topics come again with
  // later stamps, as while it waits.
  ros::NodeHandle nh;
  SimClient sim("ls");
  ASSERT_TRUE(sim.waitConnected());
  ShellResult r = shell("rosservice call /ls/pause");
  ASSERT_EQ(r.status, 0) << r.output;
  const ros::Time last_step = sim.latest().header.stamp;
  std::vector<ros::Time> stamps;
  ros::Subscriber joints = nh.subscribe<sensor_msgs::JointState>(
      "/ls/joint_states", 10, [&](const sensor_msgs::JointState::ConstPtr& m) { stamps.push_back(m->header.stamp); });
  ASSERT_TRUE(spinUntil([&] { return stamps.size() >= 3; }, 30.0)) << "no joint_states while paused";
  EXPECT_GT(stamps[0], last_step);
  EXPECT_GT(stamps[1], stamps[0]);
  EXPECT_GT(stamps[2], stamps[1]);
  // Paused, an answer waits for unpause; then it steps, later than the clock had run.
  const size_t steps = sim.steps().size();
  sim.answer(std::vector<double>(12, 0.1));
  quadruped_launch_test::spinFor(0.5);
  EXPECT_EQ(sim.steps().size(), steps) << "a paused sim stepped";
  const ros::Time paused_clock = stamps.back();
  r = shell("rosservice call /ls/unpause");
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_TRUE(sim.waitForSteps(steps + 1, 30.0)) << "the held answer did not step after unpause";
  EXPECT_GT(sim.latest().header.stamp, paused_clock) << "time went back after the pause";
}

// REP 105: the odometry is odom -> base_link, the same as the tf the sim sends, and the
// base_link's twist is the torso's (base_link is fixed to the torso at its origin).
TEST(SimByHand, OdometryIsTheTorsosGroundTruthInTheRep105Frames) {
  ros::NodeHandle nh;
  SimClient sim("ls");
  ASSERT_TRUE(sim.waitConnected());
  std::map<ros::Time, nav_msgs::Odometry::ConstPtr> odom;
  std::map<ros::Time, geometry_msgs::TwistStamped::ConstPtr> twist;
  ros::Subscriber odom_sub = nh.subscribe<nav_msgs::Odometry>(
      "/ls/odom", 100, [&](const nav_msgs::Odometry::ConstPtr& m) { odom[m->header.stamp] = m; });
  ros::Subscriber twist_sub = nh.subscribe<geometry_msgs::TwistStamped>(
      "/ls/torso_velocity", 100, [&](const geometry_msgs::TwistStamped::ConstPtr& m) { twist[m->header.stamp] = m; });
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  ASSERT_TRUE(spinUntil([&] { return odom_sub.getNumPublishers() > 0 && twist_sub.getNumPublishers() > 0; }, 30.0));
  quadruped_launch_test::spinFor(0.5);
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(sim.stepWith(std::vector<double>(12, 0.3)));
  const ros::Time stamp = sim.latest().header.stamp;
  ASSERT_TRUE(spinUntil([&] { return odom.count(stamp) && twist.count(stamp) &&
                                     buffer.canTransform("odom", "ls/base_link", stamp); }, 30.0));
  const nav_msgs::Odometry& o = *odom[stamp];
  EXPECT_EQ(o.header.frame_id, "odom");
  EXPECT_EQ(o.child_frame_id, "ls/base_link");
  EXPECT_EQ(twist[stamp]->header.frame_id, "ls/base_link");
  const geometry_msgs::TransformStamped tf = buffer.lookupTransform("odom", "ls/base_link", stamp);
  EXPECT_EQ(o.pose.pose.position.x, tf.transform.translation.x);
  EXPECT_EQ(o.pose.pose.position.y, tf.transform.translation.y);
  EXPECT_EQ(o.pose.pose.position.z, tf.transform.translation.z);
  EXPECT_EQ(o.pose.pose.orientation.w, tf.transform.rotation.w);
  EXPECT_EQ(o.pose.pose.orientation.z, tf.transform.rotation.z);
  // The twist in the torso frame: the velocimeter and gyro, as torso_velocity has them.
  EXPECT_EQ(o.twist.twist.linear.x, twist[stamp]->twist.linear.x);
  EXPECT_EQ(o.twist.twist.linear.y, twist[stamp]->twist.linear.y);
  EXPECT_EQ(o.twist.twist.angular.z, twist[stamp]->twist.angular.z);
  // The torso's height above the floor is physical (it stands on or lies near the floor).
  EXPECT_GT(o.pose.pose.position.z, 0.0);
  EXPECT_LT(o.pose.pose.position.z, 2.0);
  // And from the shell.
  const ShellResult echo = shell("rostopic echo -n 1 /ls/odom");
  EXPECT_EQ(echo.status, 0) << echo.output;
  EXPECT_NE(echo.output.find("frame_id: \"odom\""), std::string::npos) << echo.output;
  EXPECT_NE(echo.output.find("child_frame_id: \"ls/base_link\""), std::string::npos) << echo.output;
}

TEST(SimByHand, EveryMessageOfTheSuiteFromTheShell) {
  ros::NodeHandle nh("by_hand");
  // What arrived, checked by one field each (the message as the shell typed it).
  std::map<std::string, bool> got;
  ros::Subscriber s1 = nh.subscribe<quadruped_msgs::Action>(
      "action", 1, [&](const quadruped_msgs::Action::ConstPtr& m) { got["Action"] = m->step_index == 2 && m->action.size() == 2; });
  ros::Subscriber s2 = nh.subscribe<quadruped_msgs::EnvStep>(
      "step", 1, [&](const quadruped_msgs::EnvStep::ConstPtr& m) { got["EnvStep"] = m->last && m->reward == 0.25; });
  ros::Subscriber s3 = nh.subscribe<quadruped_msgs::LearnerStatistics>(
      "statistics", 1, [&](const quadruped_msgs::LearnerStatistics::ConstPtr& m) {
        got["LearnerStatistics"] = m->condition == "normal" && m->gradient_steps == 3u;
      });
  ros::Subscriber s4 = nh.subscribe<quadruped_msgs::MirrorMap>(
      "mirror_map", 1, [&](const quadruped_msgs::MirrorMap::ConstPtr& m) {
        got["MirrorMap"] = m->action_perm == std::vector<int32_t>{1, 0} && m->action_sign.size() == 2;
      });
  ros::Subscriber s5 = nh.subscribe<quadruped_msgs::RefusedActions>(
      "refused_actions", 1, [&](const quadruped_msgs::RefusedActions::ConstPtr& m) {
        got["RefusedActions"] = m->count == 2u && m->last_reason == "typed";
      });
  const std::vector<std::vector<std::string>> cases = {
      {"action", "Action", "{episode_id: 1, step_index: 2, action: [0.1, 0.2]}"},
      {"step", "EnvStep", "{episode_id: 1, step_index: 2, observation: [0.5], reward: 0.25, last: true}"},
      {"statistics", "LearnerStatistics", "{condition: normal, gradient_steps: 3, episode_return: 1.5}"},
      {"mirror_map", "MirrorMap", "{action_names: [a, b], action_perm: [1, 0], action_sign: [1, -1]}"},
      {"refused_actions", "RefusedActions", "{count: 2, last_reason: typed, wrong_size: 2}"},
  };
  for (const auto& c : cases) {
    const ShellResult r = shell("rostopic pub -1 /by_hand/" + c[0] + " quadruped_msgs/" + c[1] + " \"" + c[2] + "\"");
    EXPECT_EQ(r.status, 0) << c[1] << ": " << r.output;
    EXPECT_TRUE(spinUntil([&] { return got[c[1]]; }, 20.0)) << "no " << c[1] << " as typed from rostopic pub";
  }
  // The services' types, as rosservice reports them; the real ones are called in the tests above.
  for (const auto& service : std::vector<std::vector<std::string>>{{"/ls/reset", "quadruped_msgs/Reset"},
                                                                    {"/ls/step", "quadruped_msgs/Step"},
                                                                    {"/ls/pause", "std_srvs/Empty"},
                                                                    {"/ls/unpause", "std_srvs/Empty"}}) {
    const ShellResult r = shell("rosservice type " + service[0]);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find(service[1]), std::string::npos) << service[0] << ": " << r.output;
    const ShellResult args = shell("rosservice args " + service[0]);
    EXPECT_EQ(args.status, 0) << service[0] << ": " << args.output;
  }
  // The real mirror map from the shell.
  const ShellResult echo = shell("rostopic echo -n 1 /mirror_map/action_sign");
  EXPECT_EQ(echo.status, 0) << echo.output;
  EXPECT_NE(echo.output.find("-1"), std::string::npos) << echo.output;
}

TEST(SimByHand, BadParametersEndTheNodesAtStartUpByName) {
  struct Case {
    std::string command;
    std::string named;
  };
  const std::vector<Case> cases = {
      {"rosrun quadruped_sim sim_node __name:=bad_task _task:=jog", "parameter ~task: unknown Move task 'jog'"},
      {"rosrun quadruped_sim sim_node __name:=bad_task_type _task:=5", "parameter /bad_task_type/task holds"},
      {"rosrun quadruped_sim sim_node __name:=bad_mode _mode:=free", "parameter ~mode: mode 'free'"},
      {"rosrun quadruped_sim sim_node __name:=bad_space _action_space:=joint", "parameter ~action_space"},
      {"rosrun quadruped_sim sim_node __name:=bad_pace _mode:=paced _pace:=0", "parameter ~pace = 0"},
      {"rosrun quadruped_sim sim_node __name:=bad_idle _idle_rate:=-1", "parameter ~idle_rate = -1"},
      {"rosrun quadruped_sim sim_node __name:=bad_steps _episode_steps:=0", "parameter ~episode_steps = 0"},
      {"rosrun quadruped_sim lockstep_driver __name:=bad_driver _steps:=-3", "~steps = -3"},
      {"rosrun quadruped_symmetry symmetry_node __name:=bad_symmetry _tf_rate:=0", "~tf_rate = 0"},
  };
  for (const Case& c : cases) {
    const ShellResult r = shell(c.command);
    EXPECT_EQ(r.status, 1) << c.command << ":\n" << r.output;
    EXPECT_NE(r.output.find(c.named), std::string::npos) << c.command << ":\n" << r.output;
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_by_hand");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
