// The n-step adder against hand-computed returns: tails, truncation against termination, episode
// boundaries (including a restart in the middle of one), refusals.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>

#include "quadruped_mpo/core/n_step_adder.h"
#include "replay_test_helpers.h"

namespace quadruped_mpo {
namespace {

constexpr int kObs = 2;
constexpr int kAct = 1;

// s_k of episode e: (k, e), so a transition shows which steps and episode it joined.
Eigen::VectorXf state(int k, int episode = 0) { return Eigen::Vector2f(k, episode); }
// a_t: 100 + t.
Eigen::VectorXf action(int t) { return Eigen::Matrix<float, 1, 1>(100.0f + t); }

NStepConfig threeStep() {
  NStepConfig config;
  config.n_step = 3;
  config.discount = 0.9;
  return config;
}

ReplayBufferConfig bufferConfig() {
  ReplayBufferConfig config;
  config.capacity = 100;
  config.chunk_size = 16;
  return config;
}

void expectTransition(const Transition& tr, int t, float reward, float discount, int next_k, int episode = 0) {
  EXPECT_TRUE(tr.observation.isApprox(state(t, episode))) << "t " << t << " got s " << tr.observation.transpose();
  EXPECT_TRUE(tr.action.isApprox(action(t))) << "t " << t;
  EXPECT_NEAR(tr.reward, reward, 1e-5) << "t " << t;
  EXPECT_NEAR(tr.discount, discount, 1e-6) << "t " << t;
  EXPECT_TRUE(tr.next_observation.isApprox(state(next_k, episode)))
      << "t " << t << " got s' " << tr.next_observation.transpose();
}

// A 5-step episode with rewards r_k = k; the last step ends it with the given discount.
void runFiveSteps(NStepAdder* adder, double last_discount, bool truncated) {
  adder->observeFirst(state(0));
  for (int k = 1; k <= 5; ++k) {
    const bool last = (k == 5);
    adder->add(action(k - 1), k, last ? last_discount : 1.0, state(k), last, last && truncated);
  }
}

TEST(NStepConfig, DefaultsAndValidation) {
  NStepConfig config;
  EXPECT_EQ(config.n_step, 5);
  EXPECT_DOUBLE_EQ(config.discount, 0.99);
  config.n_step = 0;
  expectInvalidArgument([&] { config.validate(); }, "n_step");
  config = NStepConfig();
  config.discount = 1.5;
  expectInvalidArgument([&] { config.validate(); }, "discount");
  expectInvalidArgument([] { NStepAdder(nullptr); }, "replay");
}

TEST(NStepAdder, ReturnsMatchAHandComputationIncludingTheTail) {
  ReplayBuffer replay(kObs, kAct, bufferConfig());
  NStepAdder adder(&replay, threeStep());
  adder.observeFirst(state(0));
  // Nothing is complete before n steps.
  adder.add(action(0), 1, 1, state(1), false, false);
  adder.add(action(1), 2, 1, state(2), false, false);
  EXPECT_EQ(replay.size(), 0);
  adder.add(action(2), 3, 1, state(3), false, false);
  ASSERT_EQ(replay.size(), 1);
  adder.add(action(3), 4, 1, state(4), false, false);
  ASSERT_EQ(replay.size(), 2);
  adder.add(action(4), 5, 1, state(5), true, true);
  ASSERT_EQ(replay.size(), 5);
  // R_0 = 1 + 0.9*2 + 0.81*3, and so on; the last two are the 2- and 1-step tail.
  expectTransition(replay.at(0), 0, 1 + 1.8 + 2.43, 0.729f, 3);
  expectTransition(replay.at(1), 1, 2 + 2.7 + 3.24, 0.729f, 4);
  expectTransition(replay.at(2), 2, 3 + 3.6 + 4.05, 0.729f, 5);
  expectTransition(replay.at(3), 3, 4 + 4.5, 0.81f, 5);
  expectTransition(replay.at(4), 4, 5, 0.9f, 5);
  EXPECT_EQ(adder.steps(), 5);
  EXPECT_EQ(adder.transitions(), 5);
  EXPECT_EQ(adder.episodes(), 1);
  EXPECT_EQ(adder.interruptedEpisodes(), 0);
  EXPECT_FALSE(adder.inEpisode());
}

TEST(NStepAdder, TerminationDoesNotBootstrapButTruncationDoes) {
  ReplayBuffer truncated_replay(kObs, kAct, bufferConfig());
  NStepAdder truncated(&truncated_replay, threeStep());
  runFiveSteps(&truncated, 1.0, true);
  ReplayBuffer terminated_replay(kObs, kAct, bufferConfig());
  NStepAdder terminated(&terminated_replay, threeStep());
  runFiveSteps(&terminated, 0.0, false);
  ASSERT_EQ(truncated_replay.size(), 5);
  ASSERT_EQ(terminated_replay.size(), 5);
  // The windows that reach the last step (t = 2, 3, 4) bootstrap only after a truncation.
  const float truncated_discounts[5] = {0.729f, 0.729f, 0.729f, 0.81f, 0.9f};
  const float terminated_discounts[5] = {0.729f, 0.729f, 0.0f, 0.0f, 0.0f};
  for (int t = 0; t < 5; ++t) {
    EXPECT_NEAR(truncated_replay.at(t).discount, truncated_discounts[t], 1e-6) << "t " << t;
    EXPECT_NEAR(terminated_replay.at(t).discount, terminated_discounts[t], 1e-6) << "t " << t;
    // The rewards themselves are the same either way.
    EXPECT_FLOAT_EQ(truncated_replay.at(t).reward, terminated_replay.at(t).reward);
    EXPECT_TRUE(terminated_replay.at(t).next_observation.isApprox(truncated_replay.at(t).next_observation));
  }
}

TEST(NStepAdder, EndOfEpisodeWithoutTruncationOrTerminationStillBootstraps) {
  // The Move task's divergence end: last, not truncated, discount 1 (no termination in the task).
  ReplayBuffer replay(kObs, kAct, bufferConfig());
  NStepAdder adder(&replay, threeStep());
  runFiveSteps(&adder, 1.0, false);
  ASSERT_EQ(replay.size(), 5);
  EXPECT_NEAR(replay.at(4).discount, 0.9f, 1e-6);
}

TEST(NStepAdder, IntermediateDiscountsWeightLaterRewards) {
  // d_1 = 0.5: R_0 = r_1 + g d_1 r_2 + g^2 d_1 d_2 r_3, discount g^3 d_1 d_2 d_3.
  ReplayBuffer replay(kObs, kAct, bufferConfig());
  NStepAdder adder(&replay, threeStep());
  adder.observeFirst(state(0));
  adder.add(action(0), 1, 0.5, state(1), false, false);
  adder.add(action(1), 2, 1.0, state(2), false, false);
  adder.add(action(2), 3, 1.0, state(3), false, false);
  ASSERT_EQ(replay.size(), 1);
  expectTransition(replay.at(0), 0, 1 + 0.9 * 0.5 * 2 + 0.81 * 0.5 * 3, 0.729f * 0.5f, 3);
}

TEST(NStepAdder, OneStepEmitsEveryStepAtOnce) {
  ReplayBuffer replay(kObs, kAct, bufferConfig());
  NStepConfig config;
  config.n_step = 1;
  config.discount = 0.9;
  NStepAdder adder(&replay, config);
  adder.observeFirst(state(0));
  adder.add(action(0), 7, 1, state(1), false, false);
  ASSERT_EQ(replay.size(), 1);
  expectTransition(replay.at(0), 0, 7, 0.9f, 1);
  adder.add(action(1), 8, 0, state(2), true, false);
  ASSERT_EQ(replay.size(), 2);
  expectTransition(replay.at(1), 1, 8, 0.0f, 2);
}

TEST(NStepAdder, EpisodeShorterThanNIsFlushedWhole) {
  ReplayBuffer replay(kObs, kAct, bufferConfig());
  NStepAdder adder(&replay, threeStep());
  adder.observeFirst(state(0));
  adder.add(action(0), 1, 1, state(1), false, false);
  adder.add(action(1), 2, 1, state(2), true, true);
  ASSERT_EQ(replay.size(), 2);
  expectTransition(replay.at(0), 0, 1 + 1.8, 0.81f, 2);
  expectTransition(replay.at(1), 1, 2, 0.9f, 2);
}

TEST(NStepAdder, NeverJoinsTwoEpisodes) {
  ReplayBuffer replay(kObs, kAct, bufferConfig());
  NStepAdder adder(&replay, threeStep());
  // Episode 1: 2 steps, ended; episode 2: 4 steps, ended.
  adder.observeFirst(state(0, 1));
  for (int k = 1; k <= 2; ++k) adder.add(action(k - 1), 1, 1, state(k, 1), k == 2, k == 2);
  adder.observeFirst(state(0, 2));
  for (int k = 1; k <= 4; ++k) adder.add(action(k - 1), 1, 1, state(k, 2), k == 4, k == 4);
  ASSERT_EQ(replay.size(), 6);
  for (int i = 0; i < replay.size(); ++i) {
    const Transition t = replay.at(i);
    EXPECT_EQ(t.observation[1], t.next_observation[1]) << "transition " << i << " joins two episodes";
  }
  EXPECT_EQ(adder.episodes(), 2);
  // The first transition of episode 2 starts from its own first state.
  expectTransition(replay.at(2), 0, 1 + 0.9 + 0.81, 0.729f, 3, 2);
}

TEST(NStepAdder, RestartInTheMiddleTruncatesThePreviousEpisode) {
  ReplayBuffer replay(kObs, kAct, bufferConfig());
  NStepAdder adder(&replay, threeStep());
  adder.observeFirst(state(0, 1));
  for (int k = 1; k <= 4; ++k) adder.add(action(k - 1), k, 1, state(k, 1), false, false);
  ASSERT_EQ(replay.size(), 2);  // t = 0, 1 complete; t = 2, 3 pending
  // The sim restarts: the pending steps bootstrap from s_4 of episode 1, with what they have.
  adder.observeFirst(state(0, 2));
  ASSERT_EQ(replay.size(), 4);
  expectTransition(replay.at(2), 2, 3 + 0.9 * 4, 0.81f, 4, 1);
  expectTransition(replay.at(3), 3, 4, 0.9f, 4, 1);
  EXPECT_EQ(adder.interruptedEpisodes(), 1);
  EXPECT_EQ(adder.episodes(), 0);
  // Episode 2 starts clean.
  for (int k = 1; k <= 3; ++k) adder.add(action(k - 1), 10 * k, 1, state(k, 2), false, false);
  ASSERT_EQ(replay.size(), 5);
  expectTransition(replay.at(4), 0, 10 + 18 + 24.3, 0.729f, 3, 2);
  for (int i = 0; i < replay.size(); ++i) {
    EXPECT_EQ(replay.at(i).observation[1], replay.at(i).next_observation[1]) << "transition " << i;
  }
}

TEST(NStepAdder, TruncateEpisodeFlushesAndRequiresANewStart) {
  ReplayBuffer replay(kObs, kAct, bufferConfig());
  NStepAdder adder(&replay, threeStep());
  adder.truncateEpisode();  // no episode: nothing happens
  EXPECT_EQ(adder.interruptedEpisodes(), 0);
  adder.observeFirst(state(0));
  adder.add(action(0), 1, 1, state(1), false, false);
  adder.truncateEpisode();
  ASSERT_EQ(replay.size(), 1);
  expectTransition(replay.at(0), 0, 1, 0.9f, 1);
  EXPECT_FALSE(adder.inEpisode());
  EXPECT_THROW(adder.add(action(1), 1, 1, state(2), false, false), std::logic_error);
}

TEST(NStepAdder, AddOutsideAnEpisodeIsALogicError) {
  ReplayBuffer replay(kObs, kAct, bufferConfig());
  NStepAdder adder(&replay, threeStep());
  EXPECT_THROW(adder.add(action(0), 1, 1, state(1), false, false), std::logic_error);
  runFiveSteps(&adder, 1.0, true);
  EXPECT_THROW(adder.add(action(5), 1, 1, state(6), false, false), std::logic_error);
  EXPECT_EQ(replay.size(), 5);
}

TEST(NStepAdder, RefusesBadInputNamingTheFieldAndLosesNothing) {
  ReplayBuffer replay(kObs, kAct, bufferConfig());
  NStepAdder adder(&replay, threeStep());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::VectorXf bad_state = state(1);
  bad_state[0] = nan;
  expectInvalidArgument([&] { adder.observeFirst(bad_state); }, "observation[0]");
  expectInvalidArgument([&] { adder.observeFirst(Eigen::Vector3f(0, 0, 0)); }, "observation has 3");
  EXPECT_FALSE(adder.inEpisode());
  adder.observeFirst(state(0));
  adder.add(action(0), 1, 1, state(1), false, false);
  // Each refused step leaves the episode as it was.
  expectInvalidArgument([&] { adder.add(Eigen::Vector2f(1, 2), 2, 1, state(2), false, false); }, "action has 2");
  expectInvalidArgument([&] { adder.add(Eigen::Matrix<float, 1, 1>(nan), 2, 1, state(2), false, false); }, "action[0]");
  expectInvalidArgument([&] { adder.add(action(1), inf, 1, state(2), false, false); }, "reward");
  expectInvalidArgument([&] { adder.add(action(1), std::nan(""), 1, state(2), false, false); }, "reward");
  expectInvalidArgument([&] { adder.add(action(1), 1e300, 1, state(2), false, false); }, "reward");
  expectInvalidArgument([&] { adder.add(action(1), 2, 1.1, state(2), false, false); }, "discount");
  expectInvalidArgument([&] { adder.add(action(1), 2, std::nan(""), state(2), false, false); }, "discount");
  expectInvalidArgument([&] { adder.add(action(1), 2, 1, bad_state, false, false); }, "next_observation[0]");
  expectInvalidArgument([&] { adder.add(action(1), 2, 1, state(2), false, true); }, "truncated");
  expectInvalidArgument([&] { adder.add(action(1), 2, 0, state(2), true, true); }, "truncat");
  expectInvalidArgument([&] { adder.add(action(1), 2, 0, state(2), false, false); }, "last");
  EXPECT_EQ(adder.steps(), 1);
  EXPECT_EQ(replay.size(), 0);
  // The episode goes on as if the refused calls had not happened.
  adder.add(action(1), 2, 1, state(2), false, false);
  adder.add(action(2), 3, 1, state(3), true, true);
  ASSERT_EQ(replay.size(), 3);
  expectTransition(replay.at(0), 0, 1 + 1.8 + 2.43, 0.729f, 3);
  expectTransition(replay.at(1), 1, 2 + 2.7, 0.81f, 3);
  expectTransition(replay.at(2), 2, 3, 0.9f, 3);
}

}  // namespace
}  // namespace quadruped_mpo
