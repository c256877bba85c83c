// The parts Agent is composed of, each alone: the lockstep update schedule, the evaluation
// schedule and one actor's episode into the replay.
#include <gtest/gtest.h>

#include <set>

#include "quadruped_mpo/agent/actor.h"
#include "quadruped_mpo/agent/evaluation_schedule.h"
#include "quadruped_mpo/agent/update_schedule.h"

namespace quadruped_mpo {
namespace {

TEST(UpdateSchedule, RunsTheRatiosUpdatesOnlyForReadySteps) {
  UpdateSchedule schedule(0.5);
  // Steps before the replay is ready schedule nothing.
  for (int i = 0; i < 10; ++i) {
    schedule.countStep(false);
    EXPECT_EQ(schedule.takeDue(), 0);
  }
  // Then one update every second ready step, and nothing twice.
  std::int64_t updates = 0;
  for (int i = 1; i <= 1001; ++i) {
    schedule.countStep(true);
    const std::int64_t due = schedule.takeDue();
    EXPECT_EQ(due, i % 2 == 0 ? 1 : 0) << "ready step " << i;
    updates += due;
  }
  EXPECT_EQ(updates, 500);
  EXPECT_EQ(schedule.readySteps(), 1001);
  EXPECT_EQ(schedule.scheduledUpdates(), 500);
}

TEST(UpdateSchedule, RatiosAboveOneRunSeveralUpdatesPerStep) {
  UpdateSchedule schedule(3.0);
  schedule.countStep(true);
  EXPECT_EQ(schedule.takeDue(), 3);
  EXPECT_EQ(schedule.takeDue(), 0);
}

TEST(UpdateSchedule, CheckRefusesCountersTheScheduleWouldNotGive) {
  UpdateSchedule schedule(0.5);
  EXPECT_EQ(schedule.check(1000, 500), "");
  EXPECT_NE(schedule.check(1000, 499).find("499 lockstep updates run for 1000 ready steps"), std::string::npos);
  // A forged step count must not overflow: 3 * 2^62 exceeds any 64-bit integer.
  UpdateSchedule fast(3.0);
  EXPECT_NE(fast.check(std::int64_t{1} << 62, 0).find("more than a run can hold"), std::string::npos);
  // check() leaves the schedule as it was.
  EXPECT_EQ(schedule.readySteps(), 0);
}

TEST(EvaluationSchedule, ABlockOfEpisodesAfterEveryIntervalOfTraining) {
  EvaluationSchedule schedule(/*interval=*/3, /*episodes=*/2);
  std::string kinds;
  for (int episode = 0; episode < 12; ++episode) {
    const bool evaluation = schedule.nextEvaluates();
    kinds += evaluation ? 'E' : 'T';
    if (evaluation) {
      // The block ends on its second episode.
      EXPECT_EQ(schedule.evaluationFinished(), kinds.size() >= 2 && kinds[kinds.size() - 2] == 'E');
    } else {
      schedule.trainingFinished();
    }
  }
  EXPECT_EQ(kinds, "TTTEETTTEETT");
}

TEST(EvaluationSchedule, NeverEvaluatesWithIntervalZero) {
  EvaluationSchedule schedule(0, 5);
  for (int i = 0; i < 100; ++i) schedule.trainingFinished();
  EXPECT_FALSE(schedule.nextEvaluates());
}

TEST(EvaluationSchedule, EvaluationSeedsAreOneFixedSetWhateverTheRunsSeed) {
  EvaluationSchedule a(1, 3), b(1, 3);
  a.trainingFinished();
  b.trainingFinished();
  std::set<std::uint64_t> seeds;
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(a.nextSeed(11, 1 + j), b.nextSeed(99, 1 + j));
    EXPECT_EQ(a.nextSeed(11, 1 + j), EvaluationSchedule::evaluationSeed(j));
    seeds.insert(a.nextSeed(11, 1 + j));
    a.evaluationFinished();
    b.evaluationFinished();
  }
  EXPECT_EQ(seeds.size(), 3u);
  // Training episodes take their seed from the run's seed and the episode count.
  EXPECT_NE(a.nextSeed(11, 4), b.nextSeed(99, 4));
}

// Two observation entries, one action entry.
ReplayBuffer tinyReplay() {
  ReplayBufferConfig config;
  config.capacity = 64;
  config.min_size = 1;
  config.chunk_size = 64;
  return ReplayBuffer(2, 1, config);
}

TEST(Actor, RecordsTransitionsAndCutsItsChainAtAForeignStep) {
  ReplayBuffer replay = tinyReplay();
  NStepConfig n_step;
  n_step.n_step = 1;
  Actor actor(&replay, n_step, 1, 0.0f);
  EXPECT_FALSE(actor.running());
  actor.observation() = Eigen::Vector2f(0, 0);
  actor.begin(/*evaluation=*/false, 1.0);
  EXPECT_TRUE(actor.running());
  for (int t = 1; t <= 3; ++t) {
    actor.action() = Eigen::VectorXf::Constant(1, 0.1f * t);
    actor.observation() = Eigen::Vector2f(t, t);
    actor.record(1.0, 1.0, false, false);
  }
  EXPECT_EQ(replay.totalAdded(), 3);
  // A step reached by another action adds nothing, and the next transition starts there.
  actor.observation() = Eigen::Vector2f(10, 10);
  actor.recordForeign(5.0, false);
  EXPECT_EQ(replay.totalAdded(), 3);
  actor.action() = Eigen::VectorXf::Constant(1, 0.9f);
  actor.observation() = Eigen::Vector2f(11, 11);
  actor.record(1.0, 1.0, true, false);
  actor.finish();
  EXPECT_EQ(replay.totalAdded(), 4);
  EXPECT_EQ(actor.steps(), 5);
  EXPECT_DOUBLE_EQ(actor.returnSum(), 9.0);
  EXPECT_FALSE(actor.running());
  EXPECT_FALSE(actor.cut()) << "nothing runs after the last step";
}

TEST(Actor, AnEvaluationEpisodeStoresNothingButKeepsItsStates) {
  ReplayBuffer replay = tinyReplay();
  Actor actor(&replay, NStepConfig(), 1, 0.0f);
  actor.observation() = Eigen::Vector2f(1, 2);
  actor.begin(/*evaluation=*/true, 0.0);
  actor.keepState();
  actor.observation() = Eigen::Vector2f(3, 4);
  actor.record(1.0, 1.0, false, false);
  actor.keepState();
  EXPECT_EQ(replay.totalAdded(), 0);
  EXPECT_EQ(actor.visited(), (std::vector<float>{1, 2, 3, 4}));
  EXPECT_TRUE(actor.cut());
  EXPECT_TRUE(actor.visited().empty());
}

}  // namespace
}  // namespace quadruped_mpo
