// Bad input to a lockstep sim_node is refused, counted and named, and loses nothing: the
// simulation goes on exactly as the library does with the accepted actions only. Also the
// reset, step, pause and unpause services.
#include <gtest/gtest.h>
#include <quadruped_msgs/Reset.h>
#include <quadruped_msgs/Step.h>
#include <std_srvs/Empty.h>

#include <limits>

#include "quadruped_sim/move_env.h"
#include "quadruped_sim/seed_sequence.h"
#include "sim_client.h"

using quadruped_launch_test::SimClient;
using quadruped_launch_test::differences;
using quadruped_launch_test::spinFor;

namespace {

constexpr int kSimSeed = 11;  // the sim's ~seed in sim_bad_actions.test

class SimBadActions : public testing::Test {
 protected:
  // Every case starts a fresh episode (the sim lives on across cases) and counts refusals from here.
  void SetUp() override {
    ASSERT_TRUE(sim_.waitConnected()) << "no sim_node step on " << ros::names::resolve("step");
    ros::ServiceClient reset = nh_.serviceClient<quadruped_msgs::Reset>("reset");
    ASSERT_TRUE(reset.waitForExistence(ros::Duration(10.0)));
    quadruped_msgs::Reset srv;
    ASSERT_TRUE(reset.call(srv));
    ASSERT_TRUE(sim_.waitForSteps(2));
    ASSERT_EQ(sim_.latest().episode_id, srv.response.step.episode_id);
    env_.reset(sim_.latest().seed);
    base_ = sim_.refused();
  }

  // Refusals since SetUp.
  uint64_t refused() const { return sim_.refused().count - base_.count; }
  bool waitForRefused(uint64_t n) { return sim_.waitForRefused(base_.count + n); }

  bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

  ros::NodeHandle nh_;
  SimClient sim_;
  quadruped_sim::MoveEnv env_{quadruped_sim::MoveEnvConfig{}};
  quadruped_sim::SeededActions actions_{99, quadruped_sim::MoveEnv::kActionSize};
  std::string why_;
  quadruped_msgs::RefusedActions base_;
};

}  // namespace

TEST_F(SimBadActions, RefusesCountsAndGoesOn) {
  const quadruped_msgs::EnvStep start = sim_.latest();

  // Wrong length.
  sim_.answer(std::vector<double>(11, 0.0));
  ASSERT_TRUE(waitForRefused(1));
  EXPECT_EQ(sim_.refused().wrong_size - base_.wrong_size, 1u);
  EXPECT_TRUE(contains(sim_.refused().last_reason, "11 values, expected 12")) << sim_.refused().last_reason;

  // NaN and infinity.
  std::vector<double> bad(12, 0.0);
  bad[4] = std::numeric_limits<double>::quiet_NaN();
  sim_.answer(bad);
  ASSERT_TRUE(waitForRefused(2));
  EXPECT_TRUE(contains(sim_.refused().last_reason, "action[4] is nan")) << sim_.refused().last_reason;
  bad[4] = std::numeric_limits<double>::infinity();
  sim_.answer(bad);
  ASSERT_TRUE(waitForRefused(3));
  EXPECT_EQ(sim_.refused().not_finite - base_.not_finite, 2u);

  // None of them moved the sim; a good action does.
  EXPECT_EQ(sim_.latest().step_index, 0u);
  std::vector<double> action = actions_.next();
  ASSERT_TRUE(sim_.stepWith(action));
  EXPECT_EQ(differences(sim_.latest(), env_.step(action), &why_), 0) << why_;

  // An action answering the old step, one for a step not yet published, one for another episode.
  sim_.send(start.episode_id, start.step_index, actions_.next());
  ASSERT_TRUE(waitForRefused(4));
  EXPECT_EQ(sim_.refused().stale - base_.stale, 1u);
  EXPECT_TRUE(contains(sim_.refused().last_reason, "an old step")) << sim_.refused().last_reason;
  sim_.send(start.episode_id, 7, actions_.next());
  ASSERT_TRUE(waitForRefused(5));
  EXPECT_EQ(sim_.refused().not_published - base_.not_published, 1u);
  sim_.send(start.episode_id + 1, 0, actions_.next());
  ASSERT_TRUE(waitForRefused(6));
  EXPECT_EQ(sim_.refused().not_published - base_.not_published, 2u);

  // The sim went on from where it was, exactly as the library with the accepted actions only.
  for (int t = 0; t < 20; ++t) {
    action = actions_.next();
    ASSERT_TRUE(sim_.stepWith(action));
    ASSERT_EQ(differences(sim_.latest(), env_.step(action), &why_), 0) << "step " << sim_.latest().step_index << ": " << why_;
  }
  EXPECT_EQ(sim_.latest().step_index, 21u);
  EXPECT_EQ(refused(), 6u);
  const quadruped_msgs::RefusedActions& r = sim_.refused();
  EXPECT_EQ(r.count, r.wrong_size + r.not_finite + r.stale + r.not_published);
}

TEST_F(SimBadActions, ResetServiceStartsEpisodesWithTheGivenOrNextSeed) {
  ros::ServiceClient reset = nh_.serviceClient<quadruped_msgs::Reset>("reset");
  ASSERT_TRUE(reset.waitForExistence(ros::Duration(10.0)));
  const uint64_t episode = sim_.latest().episode_id;
  const size_t before = sim_.steps().size();

  quadruped_msgs::Reset srv;
  srv.request.use_seed = true;
  srv.request.seed = 1234;
  ASSERT_TRUE(reset.call(srv));
  EXPECT_TRUE(srv.response.step.first);
  EXPECT_EQ(srv.response.step.episode_id, episode + 1);
  EXPECT_EQ(srv.response.step.seed, 1234u);
  EXPECT_EQ(differences(srv.response.step, env_.reset(1234), &why_), 0) << why_;
  // The topic carries the same first step, and the episode runs from it.
  ASSERT_TRUE(sim_.waitForSteps(before + 1));
  EXPECT_EQ(sim_.latest().episode_id, episode + 1);
  const std::vector<double> action = actions_.next();
  ASSERT_TRUE(sim_.stepWith(action));
  EXPECT_EQ(differences(sim_.latest(), env_.step(action), &why_), 0) << why_;

  srv.request.use_seed = false;
  ASSERT_TRUE(reset.call(srv));
  EXPECT_EQ(srv.response.step.episode_id, episode + 2);
  EXPECT_EQ(srv.response.step.seed, quadruped_sim::episodeSeed(kSimSeed, episode + 2));
  EXPECT_GT(srv.response.step.header.stamp, sim_.latest().header.stamp);
}

TEST_F(SimBadActions, StepServiceStepsAndRefuses) {
  ros::ServiceClient step = nh_.serviceClient<quadruped_msgs::Step>("step");
  ASSERT_TRUE(step.waitForExistence(ros::Duration(10.0)));
  const quadruped_msgs::EnvStep start = sim_.latest();

  quadruped_msgs::Step srv;
  srv.request.action = actions_.next();
  ASSERT_TRUE(step.call(srv));
  EXPECT_TRUE(srv.response.accepted) << srv.response.error;
  EXPECT_EQ(srv.response.step.step_index, start.step_index + 1);
  EXPECT_EQ(differences(srv.response.step, env_.step(srv.request.action), &why_), 0) << why_;

  srv.request.action.assign(3, 0.0);
  ASSERT_TRUE(step.call(srv));
  EXPECT_FALSE(srv.response.accepted);
  EXPECT_NE(srv.response.error.find("3 values, expected 12"), std::string::npos) << srv.response.error;
  EXPECT_EQ(srv.response.step.step_index, start.step_index + 1);
  ASSERT_TRUE(waitForRefused(1));

  // The topic saw the service's step, and topics and service continue one another.
  ASSERT_TRUE(sim_.waitForSteps(3));
  EXPECT_EQ(sim_.latest().step_index, start.step_index + 1);
  const std::vector<double> action = actions_.next();
  ASSERT_TRUE(sim_.stepWith(action));
  EXPECT_EQ(differences(sim_.latest(), env_.step(action), &why_), 0) << why_;
}

TEST_F(SimBadActions, PauseHoldsAnActionUntilUnpause) {
  ros::ServiceClient pause = nh_.serviceClient<std_srvs::Empty>("pause");
  ros::ServiceClient unpause = nh_.serviceClient<std_srvs::Empty>("unpause");
  ASSERT_TRUE(pause.waitForExistence(ros::Duration(10.0)));
  ASSERT_TRUE(unpause.waitForExistence(ros::Duration(10.0)));
  std_srvs::Empty srv;
  ASSERT_TRUE(pause.call(srv));
  const size_t before = sim_.steps().size();
  const std::vector<double> action = actions_.next();
  sim_.answer(action);
  // Paused: the action is kept, not applied (the step does not come).
  spinFor(0.5);
  EXPECT_EQ(sim_.steps().size(), before);
  ASSERT_TRUE(unpause.call(srv));
  ASSERT_TRUE(sim_.waitForSteps(before + 1));
  EXPECT_EQ(differences(sim_.latest(), env_.step(action), &why_), 0) << why_;
  EXPECT_EQ(refused(), 0u) << sim_.refused().last_reason;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_bad_actions");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
