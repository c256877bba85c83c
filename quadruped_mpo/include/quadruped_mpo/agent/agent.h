// The actor/learner loop of every training path, ROS-free and MuJoCo-free, fed environment steps
// one at a time. It composes its parts as Acme does: the learner and the replay, the actors
// (actor.h: acting, exploration, n-step adder), the update schedule (update_schedule.h), the
// evaluation schedule (evaluation_schedule.h), the statistics (statistics_log.h) and the
// checkpoint (agent_checkpoint.cpp); itself it keeps the counters and the locks. The
// in-process runner (experiment.h) and the ROS learner node both drive this class, so in lockstep
// the same seed and config give the same learning curve on either path.
//
// Protocol: observe(first step) -> action, observe(step) -> action, ... observe(last step) (its
// action is zeros: only the lockstep handshake needs an answer), then the next episode's first step.
// An episode is a training episode (sampled actions, n-step transitions into the replay, gradient
// steps in lockstep) or an evaluation episode (the mean action; nothing inserted, nothing learnt),
// chosen by the agent at the first step (AgentConfig::evaluation_interval, evaluation_episodes).
// With AgentConfig::action_repeat k, observe() returns the same action for k steps and the replay
// gets one transition per action.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "quadruped_mpo/agent/actor.h"
#include "quadruped_mpo/agent/agent_config.h"
#include "quadruped_mpo/agent/evaluation_schedule.h"
#include "quadruped_mpo/core/mirror_augmentation.h"
#include "quadruped_mpo/core/mpo_learner.h"
#include "quadruped_mpo/core/replay_buffer.h"
#include "quadruped_mpo/agent/statistics_log.h"
#include "quadruped_mpo/agent/training_statistics.h"
#include "quadruped_mpo/agent/update_pipeline.h"
#include "quadruped_mpo/agent/update_schedule.h"

namespace quadruped_mpo {

// What comes with an observation (the fields of quadruped_sim::TimeStep / quadruped_msgs/EnvStep).
struct StepInfo {
  double reward = 0.0;    // for reaching this step (ignored on a first step)
  double discount = 1.0;  // 0 only for a termination
  bool first = false;     // returned by a reset
  bool last = false;      // the episode is over
  bool truncated = false; // last because of the time limit: bootstrap through it
  // The action applied before this step was not the one the agent returned (a command by hand, a
  // late answer): the step stores no transition and is counted in foreignSteps(), not in the
  // environment or evaluation steps; a training episode's n-step chain ends at the step before
  // (its pending steps bootstrap from there) and starts again at this observation. Ignored on a
  // first step.
  bool foreign_action = false;
};

class Agent {
 public:
  // Validates config (std::invalid_argument naming the field). The mirror is needed for the
  // augmented condition; given in the normal one, it only feeds policy_mirror_error (NaN without).
  explicit Agent(const AgentConfig& config, std::optional<MpoMirror> mirror = std::nullopt);

  // One environment step; returns the action to take next (the agent's storage, valid until the
  // next call; zeros after a last step). The observation is converted to float32 (as the ROS
  // EnvStep carries it). Throws std::invalid_argument naming the field for a wrong size, a
  // non-finite value or inconsistent flags, and std::logic_error for a non-first step outside an
  // episode; nothing changes then. A first step while an episode runs ends that one as interrupted
  // (its pending steps flushed to the replay, no statistics row).
  const Eigen::VectorXf& observe(const float* observation, int size, const StepInfo& info);
  const Eigen::VectorXf& observe(const double* observation, int size, const StepInfo& info);
  // The same for one of several actors (the learner node's sims) that run their episodes at the
  // same time, each with its own n-step adder into the one replay: actor in [0, kMaxActors),
  // created on first use; the calls above are actor 0's. Only actor 0 runs evaluation episodes
  // (and takes nextEpisodeSeed()); the others always train. std::invalid_argument for an actor
  // out of range.
  static constexpr int kMaxActors = 64;
  const Eigen::VectorXf& observe(int actor, const float* observation, int size, const StepInfo& info);

  // Offline data (a recorded bag): the action the robot actually took after the last observe(),
  // which the next step's transition stores instead of the one the agent chose (with action_repeat
  // k, a taken action that differs from the held one ends the hold there, as a shorter
  // transition, so that each transition holds the one action its steps took). Only inside an
  // episode (after a first or middle step, not after a last one); throws std::invalid_argument
  // for a wrong size or a non-finite entry and std::logic_error outside an episode; nothing
  // changes then.
  void setTakenAction(const float* action, int size);
  void setTakenAction(int actor, const float* action, int size);

  // The free-running schedule's gradient step: samples a batch and updates. A learner thread may
  // call it while another thread calls observe(): the state lock is held only to sample the batch
  // and to publish the result; in between observe() acts with a snapshot of the policy taken after
  // the previous update (so acting never waits for an update). One learner thread at a time.
  // Returns false without stepping while the replay holds fewer than min_replay_size transitions.
  // In lockstep and pipelined it runs one more update under the state lock (tests), the pipelined
  // schedule's updates still out first.
  bool learnerStep();
  // The pipelined schedule: waits for the updates on the worker and publishes them, so that
  // learner() may be read. No-op in the other schedules and when none are out. Episode ends,
  // interruptions and load() do it themselves (save() runs between episodes, where none are out).
  // Called mid-episode it is a publication point of its own: the acting copy takes the new
  // parameters there, so the run from then on differs from one without the call.
  void drainUpdates();

  // Pops the oldest statistics row not yet taken (one per finished episode); false when none.
  bool popRow(StatisticsRow* row);
  // Counters and means since the last row, without ending it (periodic ROS statistics).
  StatisticsRow currentStatistics() const;

  // Checkpoint: the learner's checkpoint, the agent's counters and statistics sums, the replay and
  // its sampling stream, in one file with a CRC-32, written atomically. Only between episodes
  // (std::logic_error otherwise): the environment, whose state is not here, restarts at an
  // episode boundary too. load() throws std::runtime_error naming the file and the problem
  // (missing, truncated, corrupt, another version, another config) and then leaves the agent as it
  // was. A loaded agent continues exactly as the saved one would have.
  void save(const std::string& path) const;
  void load(const std::string& path);

  // Ends every actor's running episode where it is, as a first step would (an interrupted
  // episode: its pending steps go to the replay as truncated transitions, no statistics row), so
  // that the agent is between episodes and can save: a shutdown that stops the sims too, or a
  // checkpoint while several sims run. No-op between episodes. Counts one interruption per
  // episode cut; the schedule moves on finished episodes only.
  void interruptEpisode();

  // True when no actor's episode is running (before the first step, and after a last step).
  bool betweenEpisodes() const;
  // Whether actor 0's running episode (or, between its episodes, its next one) is an evaluation episode.
  bool evaluating() const;
  // The reset seed for the next episode (between episodes; EvaluationSchedule::nextSeed). The
  // in-process runner and the ROS learner node both reset with it.
  std::uint64_t nextEpisodeSeed() const;
  // The reset seed of the j-th start state of the evaluation set.
  static std::uint64_t evaluationSeed(int j) { return EvaluationSchedule::evaluationSeed(j); }

  const AgentConfig& config() const { return config_; }
  std::int64_t gradientSteps() const;
  std::int64_t environmentSteps() const;     // training steps (evaluation steps excluded)
  std::int64_t evaluationSteps() const;
  std::int64_t episodes() const;             // finished episodes of both kinds
  std::int64_t trainingEpisodes() const;
  std::int64_t evaluationEpisodes() const;
  std::int64_t interruptedEpisodes() const;  // cut by a first step before their last
  std::int64_t foreignSteps() const;         // steps reached by an action not the agent's (StepInfo)
  std::int64_t replaySize() const;
  // The learner itself (e.g. to publish policy parameters); not locked: the caller must not use it
  // while a learner thread runs, nor in the pipelined schedule before drainUpdates().
  const MpoLearner& learner() const { return learner_; }
  // The replay (tests and tools compare contents); not locked, as learner().
  const ReplayBuffer& replay() const { return replay_; }
  const std::optional<MpoMirror>& mirror() const { return mirror_; }

 private:
  // The episode and step counts a checkpoint restores (the parts keep their own).
  struct Counters {
    std::int64_t environment_steps = 0;
    std::int64_t evaluation_steps = 0;
    std::int64_t episodes = 0;
    std::int64_t training_episodes = 0;
    std::int64_t evaluation_episodes = 0;
    std::int64_t interrupted_episodes = 0;
    std::int64_t foreign_steps = 0;  // steps reached by an action not the agent's
  };

  // The actor, created on first use; std::invalid_argument out of [0, kMaxActors).
  Actor& actorLocked(int actor);
  // Forgets every actor's episode (after a load).
  void resetActorsLocked();
  bool anyRunningLocked() const;
  const Eigen::VectorXf& observeLocked(int actor, const float* observation, int size, const StepInfo& info);
  void validateStep(const Actor& actor, const float* observation, int size, const StepInfo& info) const;
  // observation[upright_index] (NaN without one).
  double uprightOf(const Eigen::VectorXf& observation) const;
  void finishEpisode(Actor& actor);
  void interruptLocked(Actor& actor);
  bool learnerStepLocked();
  // observation_normalization: the learner's normaliser from the replay's moments, before an update.
  void setObservationMomentsLocked();
  // Prioritised replay: the last batch's priorities from the learner's TD errors, after its update.
  void updatePrioritiesLocked();
  // After an update, under the state lock: the statistics, the counters rows report and the
  // free actors' policy.
  void publishUpdate(const MpoStatistics& stats);
  // The pipelined schedule: the due updates' batches sampled now and the updates handed to the
  // worker; and the wait for them, publishing each (no-op when none are out).
  void launchUpdatesLocked(std::int64_t due);
  void finishUpdatesLocked();
  StatisticsRow countersRow() const;

  AgentConfig config_;
  std::optional<MpoMirror> mirror_;
  MpoLearner learner_;
  ReplayBuffer replay_;
  NStepConfig n_step_config_;
  std::mt19937_64 replay_rng_;
  TransitionBatch batch_;
  Counters counters_;
  UpdateSchedule updates_;
  EvaluationSchedule evaluations_;
  StatisticsLog statistics_;
  ActingPolicy acting_policy_;

  // The actors (unique_ptr: an adder points at the replay, and a reference handed out must survive
  // another actor's creation).
  std::vector<std::unique_ptr<Actor>> actors_;

  // The learner's counters as of the last published update (readable without the learner).
  std::int64_t learner_steps_ = 0;
  std::int64_t skipped_updates_ = 0;

  // Lock order: learner_mutex_ (whole learnerStep, save, load) before mutex_ (all other state).
  mutable std::mutex learner_mutex_;
  mutable std::mutex mutex_;

  // The pipelined schedule's batches and results of the updates out, and its worker (last, so that
  // it is destroyed first: it waits for an update still running on the members above).
  std::vector<TransitionBatch> pipeline_batches_;
  std::vector<MpoStatistics> pipeline_stats_;
  std::unique_ptr<UpdatePipeline> pipeline_;
};

}  // namespace quadruped_mpo
