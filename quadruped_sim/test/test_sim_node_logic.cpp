// The sim node's ROS-free logic: action gate, seed sequences, monotonic sim clock.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <vector>

#include "quadruped_sim/action_gate.h"
#include "quadruped_sim/seed_sequence.h"
#include "quadruped_sim/sim_clock.h"

using namespace quadruped_sim;

namespace {
std::vector<double> zeros(int n) { return std::vector<double>(n, 0.0); }
}  // namespace

TEST(SimMode, ParsesBothModesAndNamesTheBadOne) {
  EXPECT_EQ(parseSimMode("lockstep"), SimMode::kLockstep);
  EXPECT_EQ(parseSimMode("paced"), SimMode::kPaced);
  EXPECT_STREQ(toString(SimMode::kPaced), "paced");
  try {
    parseSimMode("fast");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'fast'"), std::string::npos) << e.what();
  }
}

TEST(ActionGate, RefusesANonPositiveSize) {
  EXPECT_THROW(ActionGate(SimMode::kLockstep, 0), std::invalid_argument);
}

TEST(ActionGate, LockstepRefusesEverythingBeforeTheFirstStep) {
  ActionGate gate(SimMode::kLockstep, 12);
  const auto a = zeros(12);
  const GateVerdict v = gate.check(0, 0, a.data(), 12);
  EXPECT_EQ(v.refusal, Refusal::kNotPublished);
  EXPECT_NE(v.reason.find("no step has been published"), std::string::npos) << v.reason;
  EXPECT_EQ(gate.counts().not_published, 1u);
}

TEST(ActionGate, LockstepNamesWrongSizeAndNonFiniteEntries) {
  ActionGate gate(SimMode::kLockstep, 12);
  gate.published(0, 0);
  auto a = zeros(11);
  GateVerdict v = gate.check(0, 0, a.data(), 11);
  EXPECT_EQ(v.refusal, Refusal::kWrongSize);
  EXPECT_NE(v.reason.find("11 values, expected 12"), std::string::npos) << v.reason;

  a = zeros(12);
  a[7] = std::numeric_limits<double>::quiet_NaN();
  v = gate.check(0, 0, a.data(), 12);
  EXPECT_EQ(v.refusal, Refusal::kNotFinite);
  EXPECT_NE(v.reason.find("action[7] is nan"), std::string::npos) << v.reason;

  a[7] = 0.0;
  a[2] = -std::numeric_limits<double>::infinity();
  v = gate.check(0, 0, a.data(), 12);
  EXPECT_EQ(v.refusal, Refusal::kNotFinite);
  EXPECT_NE(v.reason.find("action[2] is -inf"), std::string::npos) << v.reason;

  // A malformed action that is also late is reported for its values.
  a = zeros(3);
  EXPECT_EQ(gate.check(5, 9, a.data(), 3).refusal, Refusal::kWrongSize);

  // The refusals left the step unanswered: a good action is still accepted.
  a = zeros(12);
  EXPECT_TRUE(gate.check(0, 0, a.data(), 12).accepted());
  const RefusalCounts& c = gate.counts();
  EXPECT_EQ(c.total, 4u);
  EXPECT_EQ(c.wrong_size, 2u);
  EXPECT_EQ(c.not_finite, 2u);
  EXPECT_EQ(c.last_reason, "action has 3 values, expected 12");
}

TEST(ActionGate, LockstepAcceptsOnlyTheLatestStepOnce) {
  ActionGate gate(SimMode::kLockstep, 12);
  const auto a = zeros(12);
  gate.published(2, 5);
  GateVerdict v = gate.check(2, 4, a.data(), 12);
  EXPECT_EQ(v.refusal, Refusal::kStale);
  EXPECT_NE(v.reason.find("episode 2 step 4, an old step (latest step: episode 2 step 5)"), std::string::npos)
      << v.reason;
  EXPECT_EQ(gate.check(2, 6, a.data(), 12).refusal, Refusal::kNotPublished);
  EXPECT_EQ(gate.check(3, 0, a.data(), 12).refusal, Refusal::kNotPublished);
  EXPECT_EQ(gate.check(1, 5, a.data(), 12).refusal, Refusal::kStale);
  EXPECT_TRUE(gate.check(2, 5, a.data(), 12).accepted());
  v = gate.check(2, 5, a.data(), 12);
  EXPECT_EQ(v.refusal, Refusal::kStale);
  EXPECT_NE(v.reason.find("already answered"), std::string::npos) << v.reason;

  // The next step (here a new episode) opens the gate again, for that step only.
  gate.published(3, 0);
  EXPECT_EQ(gate.check(2, 5, a.data(), 12).refusal, Refusal::kStale);
  EXPECT_TRUE(gate.check(3, 0, a.data(), 12).accepted());
  const RefusalCounts& c = gate.counts();
  EXPECT_EQ(c.total, 6u);
  EXPECT_EQ(c.stale, 4u);
  EXPECT_EQ(c.not_published, 2u);
  EXPECT_EQ(c.total, c.wrong_size + c.not_finite + c.stale + c.not_published);
}

TEST(ActionGate, PacedAcceptsLateActionsInOrderWithinTheEpisode) {
  ActionGate gate(SimMode::kPaced, 12);
  const auto a = zeros(12);
  gate.published(0, 3);
  EXPECT_TRUE(gate.check(0, 1, a.data(), 12).accepted());
  gate.published(0, 4);
  // The same step twice is fine in paced mode (the later one replaces the held action) ...
  EXPECT_TRUE(gate.check(0, 1, a.data(), 12).accepted());
  // ... an older one than the held action is not, nor a future step or another episode.
  const GateVerdict v = gate.check(0, 0, a.data(), 12);
  EXPECT_EQ(v.refusal, Refusal::kStale);
  EXPECT_NE(v.reason.find("older than the held action's step 1"), std::string::npos) << v.reason;
  EXPECT_EQ(gate.check(0, 5, a.data(), 12).refusal, Refusal::kNotPublished);
  EXPECT_TRUE(gate.check(0, 4, a.data(), 12).accepted());
  gate.published(1, 0);
  EXPECT_EQ(gate.check(0, 4, a.data(), 12).refusal, Refusal::kStale);
  // A new episode forgets the old held step.
  EXPECT_TRUE(gate.check(1, 0, a.data(), 12).accepted());
  EXPECT_EQ(gate.counts().total, 3u);
}

TEST(ActionGate, CheckValuesIgnoresTheStepButNotTheValues) {
  ActionGate gate(SimMode::kLockstep, 12);
  gate.published(0, 0);
  auto a = zeros(12);
  EXPECT_TRUE(gate.checkValues(a.data(), 12).accepted());
  a[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(gate.checkValues(a.data(), 12).refusal, Refusal::kNotFinite);
  EXPECT_EQ(gate.checkValues(nullptr, 0).refusal, Refusal::kWrongSize);
  EXPECT_EQ(gate.counts().total, 2u);
}

TEST(ActionGate, ACommandIsRefusedWhileActionsDriveTheSim) {
  for (const SimMode mode : {SimMode::kLockstep, SimMode::kPaced}) {
    ActionGate gate(mode, 12);
    const auto a = zeros(12);
    gate.published(0, 0);
    // Nobody answers by Action yet: a command answers (by hand), publishers or not.
    EXPECT_TRUE(gate.checkCommand(a.data(), 12, /*action_publishers=*/true).accepted());
    EXPECT_FALSE(gate.drivenByActions());
    gate.published(0, 1);
    // An Action answers: while its publisher is there, a command is refused and says why.
    EXPECT_TRUE(gate.check(0, 1, a.data(), 12).accepted());
    EXPECT_TRUE(gate.drivenByActions());
    gate.published(0, 2);
    const GateVerdict v = gate.checkCommand(a.data(), 12, true);
    EXPECT_EQ(v.refusal, Refusal::kDriven) << toString(mode);
    EXPECT_NE(v.reason.find("while Actions drive this sim"), std::string::npos) << v.reason;
    // A refused command leaves the step to the driver.
    EXPECT_TRUE(gate.check(0, 2, a.data(), 12).accepted()) << toString(mode);
    gate.published(1, 0);  // a new episode (the driver's reset) does not free the sim
    EXPECT_EQ(gate.checkCommand(a.data(), 12, true).refusal, Refusal::kDriven);
    // The driver gone (no publisher of Actions): commands answer again.
    EXPECT_TRUE(gate.checkCommand(a.data(), 12, false).accepted());
    // A bad command is refused for its values first.
    EXPECT_EQ(gate.checkCommand(a.data(), 3, true).refusal, Refusal::kWrongSize);
    // A step call is not an Action either: a command may follow it.
    gate.published(1, 1);
    EXPECT_TRUE(gate.check(1, 1, a.data(), 12).accepted());
    gate.published(1, 2);
    EXPECT_TRUE(gate.checkValues(a.data(), 12).accepted());
    EXPECT_TRUE(gate.checkCommand(a.data(), 12, true).accepted());
    const RefusalCounts& c = gate.counts();
    EXPECT_EQ(c.driven, 2u);
    EXPECT_EQ(c.total, 3u);
    EXPECT_EQ(c.total, c.wrong_size + c.not_finite + c.stale + c.not_published + c.driven);
  }
}

TEST(EpisodeSeed, IsAFunctionOfBaseAndEpisodeWithoutCollisions) {
  std::set<uint64_t> seen;
  for (uint64_t base = 0; base < 20; ++base) {
    for (uint64_t episode = 0; episode < 200; ++episode) {
      EXPECT_EQ(episodeSeed(base, episode), episodeSeed(base, episode));
      seen.insert(episodeSeed(base, episode));
    }
  }
  // Neighbouring bases do not share episodes (seed + episode would).
  EXPECT_EQ(seen.size(), 20u * 200u);
}

TEST(SeededActions, ReproducibleInRangeAndSeedDependent) {
  SeededActions a(7, 12, -1.0, 1.1), b(7, 12, -1.0, 1.1), c(8, 12, -1.0, 1.1);
  double sum = 0.0;
  int differ = 0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    const auto x = a.next(), y = b.next(), z = c.next();
    ASSERT_EQ(x.size(), 12u);
    for (int i = 0; i < 12; ++i) {
      EXPECT_EQ(x[i], y[i]);
      EXPECT_GE(x[i], -1.0);
      EXPECT_LT(x[i], 1.1);
      differ += x[i] != z[i];
      sum += x[i];
    }
  }
  EXPECT_EQ(differ, n * 12);
  // Uniform on [-1, 1.1): mean 0.05; 24000 draws put the sample mean within about 0.004 of it.
  EXPECT_NEAR(sum / (n * 12), 0.05, 0.02);
}

TEST(SeededActions, RefusesEmptyRangesAndSizes) {
  EXPECT_THROW(SeededActions(0, 0), std::invalid_argument);
  EXPECT_THROW(SeededActions(0, 3, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(SeededActions(0, 3, 0.0, std::nan("")), std::invalid_argument);
}

TEST(SimClock, LaysEpisodesEndToEnd) {
  SimClock clock(0.02);
  clock.beginEpisode(0.0);
  EXPECT_DOUBLE_EQ(clock.stamp(0.0), 0.0);
  EXPECT_DOUBLE_EQ(clock.stamp(0.02), 0.02);
  EXPECT_DOUBLE_EQ(clock.stamp(20.0), 20.0);
  // The next episode restarts MuJoCo time at 0 (or anywhere): its first stamp follows by a control step.
  clock.beginEpisode(0.0);
  EXPECT_DOUBLE_EQ(clock.stamp(0.0), 20.02);
  EXPECT_DOUBLE_EQ(clock.stamp(0.5), 20.52);
  clock.beginEpisode(3.0);
  EXPECT_DOUBLE_EQ(clock.stamp(3.0), 20.54);
  EXPECT_DOUBLE_EQ(clock.last(), 20.54);
  // A reset without a step in between still moves on.
  clock.beginEpisode(0.0);
  EXPECT_DOUBLE_EQ(clock.stamp(0.0), 20.56);
}

TEST(SimClock, IdleTimeMovesTheClockAndTheEpisodesLaterStampsOn) {
  SimClock clock(0.02);
  EXPECT_THROW(clock.idle(0.2), std::logic_error);  // nothing stamped yet
  clock.beginEpisode(0.0);
  EXPECT_DOUBLE_EQ(clock.stamp(0.0), 0.0);
  EXPECT_DOUBLE_EQ(clock.stamp(0.02), 0.02);
  // Standing still twice for 0.2 s: fresh stamps, each later than the last.
  EXPECT_DOUBLE_EQ(clock.idle(0.2), 0.22);
  EXPECT_DOUBLE_EQ(clock.idle(0.2), 0.42);
  EXPECT_DOUBLE_EQ(clock.last(), 0.42);
  // The episode's next step follows the time stood still by one control step, never before it.
  EXPECT_DOUBLE_EQ(clock.stamp(0.04), 0.44);
  // And the next episode follows the last stamp, idle time included.
  EXPECT_DOUBLE_EQ(clock.idle(0.1), 0.54);
  clock.beginEpisode(0.0);
  EXPECT_DOUBLE_EQ(clock.stamp(0.0), 0.56);
  EXPECT_THROW(clock.idle(0.0), std::invalid_argument);
  EXPECT_THROW(clock.idle(-0.1), std::invalid_argument);
  EXPECT_THROW(clock.idle(std::nan("")), std::invalid_argument);
  EXPECT_DOUBLE_EQ(clock.last(), 0.56);  // refused idle times changed nothing
}

TEST(SimClock, RefusesTimeGoingBackwardsAndBadTimesteps) {
  SimClock clock(0.02);
  clock.beginEpisode(0.0);
  clock.stamp(1.0);
  EXPECT_THROW(clock.stamp(0.5), std::logic_error);
  EXPECT_THROW(SimClock(0.0), std::invalid_argument);
  EXPECT_THROW(SimClock(-1.0), std::invalid_argument);
}
