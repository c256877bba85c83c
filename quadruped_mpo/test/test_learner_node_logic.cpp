// The learner node's ROS-free decisions: which EnvSteps reach the agent, when a sim's episode is
// given up and how long its outage lasted, and which mirror maps it accepts.
#include <gtest/gtest.h>

#include "applied_action.h"
#include "mirror_from_message.h"
#include "parameter_errors.h"
#include "quadruped_mpo/agent/agent_config.h"
#include "quadruped_symmetry/move_mirror.h"
#include "sim_watch.h"
#include "step_stream.h"

using quadruped_mpo_node::AppliedBy;
using quadruped_mpo_node::foreignAnswer;
using quadruped_mpo_node::SimFaults;
using quadruped_mpo_node::SimWatch;
using quadruped_mpo_node::StepStream;
using quadruped_mpo_node::StepVerdict;

namespace {
constexpr std::uint64_t kSession = 0x5e55;  // one sim process's session
}  // namespace

TEST(StepStream, FeedsAnEpisodeInOrderAndDropsDuplicates) {
  StepStream s;
  EXPECT_EQ(s.accept(kSession, 0, 0, true, false), StepVerdict::kFirst);
  EXPECT_TRUE(s.inEpisode());
  EXPECT_EQ(s.accept(kSession, 0, 0, true, false), StepVerdict::kStale);  // the reset's answer, then its topic copy
  EXPECT_EQ(s.accept(kSession, 0, 1, false, false), StepVerdict::kNext);
  EXPECT_EQ(s.accept(kSession, 0, 1, false, false), StepVerdict::kStale);
  EXPECT_EQ(s.accept(kSession, 0, 2, false, true), StepVerdict::kNext);
  EXPECT_FALSE(s.inEpisode());
  EXPECT_EQ(s.accept(kSession, 0, 2, false, true), StepVerdict::kStale);
  EXPECT_EQ(s.accept(kSession, 1, 0, true, false), StepVerdict::kFirst);
  EXPECT_EQ(s.staleSteps(), 3u);
  EXPECT_EQ(s.brokenEpisodes(), 0u);
}

TEST(StepStream, AGapCutsTheEpisodeAndItsLaterStepsAreStale) {
  StepStream s;
  ASSERT_EQ(s.accept(kSession, 4, 0, true, false), StepVerdict::kFirst);
  ASSERT_EQ(s.accept(kSession, 4, 1, false, false), StepVerdict::kNext);
  EXPECT_EQ(s.accept(kSession, 4, 3, false, false), StepVerdict::kBroken);  // step 2 was lost
  EXPECT_FALSE(s.inEpisode());
  EXPECT_EQ(s.accept(kSession, 4, 4, false, false), StepVerdict::kStale);   // never joined to steps 0..1
  EXPECT_EQ(s.accept(kSession, 4, 5, false, true), StepVerdict::kStale);
  EXPECT_EQ(s.accept(kSession, 5, 0, true, false), StepVerdict::kFirst);
  EXPECT_EQ(s.brokenEpisodes(), 1u);
}

TEST(StepStream, ANewEpisodeWithoutItsFirstStepIsBroken) {
  StepStream s;
  ASSERT_EQ(s.accept(kSession, 0, 0, true, false), StepVerdict::kFirst);
  ASSERT_EQ(s.accept(kSession, 0, 1, false, false), StepVerdict::kNext);
  // Episode 1's first step was lost: its step 1 must not continue episode 0.
  EXPECT_EQ(s.accept(kSession, 1, 1, false, false), StepVerdict::kBroken);
  EXPECT_EQ(s.accept(kSession, 1, 2, false, false), StepVerdict::kStale);
  // A learner that starts in the middle of a sim's episode never opens it.
  StepStream late;
  EXPECT_EQ(late.accept(kSession, 7, 30, false, false), StepVerdict::kBroken);
  EXPECT_EQ(late.accept(kSession, 7, 31, false, false), StepVerdict::kStale);
}

TEST(StepStream, SkipBeforeMakesEarlierEpisodesStale) {
  StepStream s;
  s.skipBefore(kSession, 3);  // a reset opened episode 3; the sim's latched episode 2 arrives late
  EXPECT_EQ(s.accept(kSession, 2, 0, true, false), StepVerdict::kStale);
  EXPECT_EQ(s.accept(kSession, 2, 5, false, false), StepVerdict::kStale);
  EXPECT_EQ(s.accept(kSession, 3, 0, true, false), StepVerdict::kFirst);
  EXPECT_EQ(s.accept(kSession, 3, 1, false, false), StepVerdict::kNext);
}

TEST(StepStream, ASimRestartEndsTheEpisodeAndItsNewIdsAreNotStale) {
  StepStream s;
  ASSERT_EQ(s.accept(kSession, 0, 0, true, false), StepVerdict::kFirst);
  ASSERT_EQ(s.accept(kSession, 5, 0, true, false), StepVerdict::kFirst);
  ASSERT_EQ(s.accept(kSession, 5, 1, false, false), StepVerdict::kNext);
  // The sim is restarted: its new process counts episodes from 0 again.
  const std::uint64_t restarted = kSession + 1;
  EXPECT_EQ(s.accept(restarted, 0, 0, true, false), StepVerdict::kRestarted);
  EXPECT_FALSE(s.inEpisode());
  EXPECT_EQ(s.restarts(), 1u);
  // The rest of that unasked-for episode is not the learner's; its reset opens episode 1.
  EXPECT_EQ(s.accept(restarted, 0, 1, false, false), StepVerdict::kStale);
  s.skipBefore(restarted, 1);
  EXPECT_EQ(s.accept(restarted, 1, 0, true, false), StepVerdict::kFirst);
  EXPECT_EQ(s.accept(restarted, 1, 1, false, false), StepVerdict::kNext);
  // A leftover of the old process (a late message) is another restart, never a continuation.
  EXPECT_EQ(s.accept(kSession, 5, 2, false, false), StepVerdict::kRestarted);
  EXPECT_FALSE(s.inEpisode());
}

TEST(StepStream, AResetInANewSessionStartsTheStreamThere) {
  // A sim that restarted while another sim had the agent's turn: its reset's answer is the start.
  StepStream s;
  ASSERT_EQ(s.accept(kSession, 9, 0, true, false), StepVerdict::kFirst);
  EXPECT_TRUE(s.skipBefore(kSession + 1, 1));
  EXPECT_EQ(s.accept(kSession + 1, 1, 0, true, false), StepVerdict::kFirst);
  EXPECT_EQ(s.restarts(), 1u);  // counted as a restart all the same
  // A reset of the same process, and the first reset of all, are no restart.
  EXPECT_FALSE(s.skipBefore(kSession + 1, 2));
  StepStream fresh;
  EXPECT_FALSE(fresh.skipBefore(kSession, 0));
  EXPECT_EQ(fresh.restarts(), 0u);
}

TEST(SimWatch, AnUnansweredStepIsSentAgainOnceThenGivenUp) {
  SimWatch w;
  EXPECT_EQ(w.check(100.0, 2.0), SimWatch::Check::kFine);  // nothing awaited
  EXPECT_FALSE(w.awaiting());
  w.answered(100.0);
  EXPECT_TRUE(w.awaiting());
  EXPECT_EQ(w.check(101.9, 2.0), SimWatch::Check::kFine);
  EXPECT_EQ(w.check(102.0, 2.0), SimWatch::Check::kResend);
  EXPECT_EQ(w.check(103.9, 2.0), SimWatch::Check::kFine);  // the resend restarts the clock
  EXPECT_FALSE(w.inOutage());
  EXPECT_EQ(w.check(104.0, 2.0), SimWatch::Check::kGiveUp);
  EXPECT_TRUE(w.inOutage());
  EXPECT_EQ(w.outageStart(), 104.0);
  EXPECT_EQ(w.check(110.0, 2.0), SimWatch::Check::kFine);  // given up: nothing awaited any more
  EXPECT_FALSE(w.awaiting());
  EXPECT_EQ(w.resentAnswers(), 1u);
  EXPECT_EQ(w.timeouts(), 1u);
  // A step in time clears the deadline; a timeout of 0 never fires.
  w.answered(200.0);
  w.stepped();
  EXPECT_FALSE(w.awaiting());
  EXPECT_EQ(w.check(300.0, 2.0), SimWatch::Check::kFine);
  w.answered(300.0);
  EXPECT_EQ(w.check(1e6, 0.0), SimWatch::Check::kFine);
}

TEST(SimWatch, AnOutageRunsFromTheGiveUpToTheResetThatWorks) {
  SimWatch w;
  EXPECT_LT(w.resetWorked(10.0), 0.0);  // a reset with no outage before it
  w.answered(10.0);
  ASSERT_EQ(w.check(12.0, 2.0), SimWatch::Check::kResend);
  ASSERT_EQ(w.check(14.0, 2.0), SimWatch::Check::kGiveUp);
  // The sim's host stays unreachable: each reset fails, within the one outage.
  w.resetFailed(14.5);
  w.resetFailed(17.5);
  w.resetFailed(20.5);
  EXPECT_EQ(w.outageStart(), 14.0);
  EXPECT_EQ(w.outageFailedResets(), 3u);
  EXPECT_DOUBLE_EQ(w.resetWorked(34.0), 20.0);
  EXPECT_FALSE(w.inOutage());
  EXPECT_EQ(w.outages(), 1u);
  EXPECT_EQ(w.failedResets(), 3u);
  EXPECT_DOUBLE_EQ(w.longestOutage(), 20.0);
  EXPECT_TRUE(w.resetDue(34.0, 0.5));  // no outage: at once
  // A sim gone before its first reset: the outage begins at the first failed reset.
  w.resetFailed(50.0);
  EXPECT_EQ(w.outageStart(), 50.0);
  EXPECT_EQ(w.outageFailedResets(), 1u);
  EXPECT_DOUBLE_EQ(w.resetWorked(55.0), 5.0);
  EXPECT_EQ(w.outages(), 2u);
  EXPECT_DOUBLE_EQ(w.longestOutage(), 20.0);
}

TEST(SimWatch, InAnOutageAResetIsTriedAgainOnlyAfterTheRetryInterval) {
  SimWatch w;
  EXPECT_TRUE(w.resetDue(0.0, 0.5));
  w.answered(0.0);
  w.check(1.0, 1.0);
  ASSERT_EQ(w.check(2.0, 1.0), SimWatch::Check::kGiveUp);
  EXPECT_TRUE(w.resetDue(2.0, 0.5));  // the give-up's own reset goes at once
  w.resetFailed(2.1);
  EXPECT_FALSE(w.resetDue(2.2, 0.5));
  EXPECT_FALSE(w.resetDue(2.59, 0.5));
  EXPECT_TRUE(w.resetDue(2.6, 0.5));
  w.resetFailed(2.6);
  EXPECT_FALSE(w.resetDue(3.0, 0.5));
  w.resetWorked(3.2);
  EXPECT_TRUE(w.resetDue(3.2, 0.5));
}

TEST(SimFaults, SumsTheSimsAndSaysThemInTheDoneMarker) {
  SimWatch a, b;
  a.answered(0.0);
  a.check(1.0, 1.0);
  a.check(2.0, 1.0);
  a.resetFailed(3.0);
  a.resetWorked(7.5);
  b.resetFailed(1.0);
  b.resetWorked(2.0);
  StepStream restarted, broken;
  restarted.accept(kSession, 0, 0, true, false);
  restarted.accept(kSession + 1, 0, 0, true, false);
  broken.accept(kSession, 0, 0, true, false);
  broken.accept(kSession, 0, 2, false, false);
  SimFaults faults;
  faults.add(a, restarted);
  faults.add(b, broken);
  EXPECT_EQ(faults.timeouts, 1u);
  EXPECT_EQ(faults.resent_answers, 1u);
  EXPECT_EQ(faults.failed_resets, 2u);
  EXPECT_EQ(faults.outages, 2u);
  EXPECT_DOUBLE_EQ(faults.longest_outage_s, 5.5);
  EXPECT_EQ(faults.restarts, 1u);
  EXPECT_EQ(faults.broken_episodes, 1u);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"sim_timeouts", "1"}, {"sim_resent_answers", "1"}, {"sim_failed_resets", "2"}, {"sim_outages", "2"},
      {"sim_longest_outage_s", "5.5"}, {"sim_restarts", "1"}, {"sim_broken_episodes", "1"}};
  EXPECT_EQ(faults.doneLines(), expected);
}

namespace {

quadruped_msgs::MirrorMap goodMap() {
  const quadruped_symmetry::SagittalMirror mirror = quadruped_symmetry::deriveMoveMirror();
  quadruped_msgs::MirrorMap msg;
  msg.observation_perm = mirror.observation.perm();
  msg.observation_sign.assign(mirror.observation.sign().begin(), mirror.observation.sign().end());
  msg.action_perm = mirror.action.perm();
  msg.action_sign.assign(mirror.action.sign().begin(), mirror.action.sign().end());
  return msg;
}

// The message of the std::invalid_argument mirrorFromMessage throws ("" if none).
std::string refusal(const quadruped_msgs::MirrorMap& msg, int observation_dim = 78, int action_dim = 12) {
  try {
    quadruped_mpo_node::mirrorFromMessage(msg, observation_dim, action_dim, "/mirror_map");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(AppliedAction, OnlyTheLearnersOwnAnswerToTheStepBeforeIsItsOwn) {
  const std::vector<double> answer{0.25, -0.5, 0.125};
  const auto action = static_cast<std::uint8_t>(AppliedBy::kAction);
  EXPECT_EQ(foreignAnswer(action, 7, answer, 7, answer), "");
  // Another step's answer (a paced sim's held one), other values, or no Action at all.
  EXPECT_NE(foreignAnswer(action, 6, answer, 7, answer).find("answering step 6"), std::string::npos);
  EXPECT_NE(foreignAnswer(action, 7, {0.25, -0.5, 0.0}, 7, answer).find("other values"), std::string::npos);
  EXPECT_NE(foreignAnswer(static_cast<std::uint8_t>(AppliedBy::kCommand), 0, answer, 7, answer).find("command"),
            std::string::npos);
  EXPECT_NE(foreignAnswer(static_cast<std::uint8_t>(AppliedBy::kStep), 0, answer, 7, answer).find("step service"),
            std::string::npos);
  EXPECT_NE(foreignAnswer(static_cast<std::uint8_t>(AppliedBy::kNone), 0, {0, 0, 0}, 7, answer), "");
  EXPECT_NE(foreignAnswer(9, 7, answer, 7, answer).find("unknown"), std::string::npos);
}

TEST(ParameterErrors, TheAgentsChecksAreSaidAsTheParameters) {
  quadruped_mpo::AgentConfig config;
  config.mpo.batch_size = -5;
  std::string message;
  try {
    config.validate();
  } catch (const std::invalid_argument& e) {
    message = quadruped_mpo_node::asParameterMessage(e.what());
  }
  EXPECT_EQ(message.rfind("parameter ~batch_size = -5 is invalid", 0), 0u) << message;
  EXPECT_EQ(message.find("MpoConfig"), std::string::npos) << message;
  // An agent field is said as its parameter too.
  EXPECT_EQ(quadruped_mpo_node::asParameterMessage("MpoConfig.n_step = 0 is invalid: must be >= 1"),
            "parameter ~n_step = 0 is invalid: must be >= 1");
  EXPECT_EQ(quadruped_mpo_node::asParameterMessage("AgentConfig.evaluation_interval = -1 is invalid: x"),
            "parameter ~evaluation_interval = -1 is invalid: x");
  EXPECT_EQ(quadruped_mpo_node::asParameterMessage("something else"), "something else");
}

TEST(MirrorFromMessage, TheSymmetryNodesMapIsTheLibrarysMirror) {
  const quadruped_symmetry::SagittalMirror mirror = quadruped_symmetry::deriveMoveMirror();
  const quadruped_mpo::MpoMirror m = quadruped_mpo_node::mirrorFromMessage(goodMap(), 78, 12, "/mirror_map");
  EXPECT_EQ(m.observation.perm(), mirror.observation.perm());
  EXPECT_EQ(m.observation.sign(), mirror.observation.sign());
  EXPECT_EQ(m.action.perm(), mirror.action.perm());
  EXPECT_EQ(m.action.sign(), mirror.action.sign());
}

TEST(MirrorFromMessage, RefusesMapsThatDoNotFitTheLayout) {
  quadruped_msgs::MirrorMap short_observation = goodMap();
  short_observation.observation_perm.pop_back();
  short_observation.observation_sign.pop_back();
  const std::string why = refusal(short_observation);
  EXPECT_NE(why.find("/mirror_map"), std::string::npos) << why;
  EXPECT_NE(why.find("observation_perm has 77 entries"), std::string::npos) << why;
  EXPECT_NE(why.find("78"), std::string::npos) << why;
  EXPECT_NE(why.find("~observation_dim"), std::string::npos) << why;

  // The learner's own sizes count: a right map for another layout is refused too.
  EXPECT_NE(refusal(goodMap(), 78, 8).find("action_perm has 12 entries"), std::string::npos);

  quadruped_msgs::MirrorMap short_sign = goodMap();
  short_sign.action_sign.pop_back();
  EXPECT_NE(refusal(short_sign).find("action_sign has 11 entries"), std::string::npos) << refusal(short_sign);
}

TEST(MirrorFromMessage, RefusesWhatIsNotAMirror) {
  quadruped_msgs::MirrorMap repeated = goodMap();
  repeated.action_perm[1] = repeated.action_perm[0];  // not a permutation
  EXPECT_NE(refusal(repeated).find("action"), std::string::npos);

  quadruped_msgs::MirrorMap zero_sign = goodMap();
  zero_sign.observation_sign[3] = 0;
  EXPECT_NE(refusal(zero_sign).find("observation"), std::string::npos);

  // A 3-cycle is a permutation but mirroring twice would not give the input back.
  quadruped_msgs::MirrorMap cycle = goodMap();
  for (int i = 0; i < 12; ++i) cycle.action_perm[i] = i;
  cycle.action_perm[0] = 1;
  cycle.action_perm[1] = 2;
  cycle.action_perm[2] = 0;
  EXPECT_NE(refusal(cycle).find("not its own inverse"), std::string::npos) << refusal(cycle);
}
