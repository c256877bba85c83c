// The acting side of the agent, as Acme splits it: the policy an actor acts with, and one actor's
// running episode (its exploration noise and its n-step adder into the shared replay).
#pragma once

#include <Eigen/Core>

#include <limits>
#include <random>
#include <vector>

#include "quadruped_mpo/agent/agent_config.h"
#include "quadruped_mpo/core/exploration_noise.h"
#include "quadruped_mpo/core/gaussian_policy.h"
#include "quadruped_mpo/core/mirror_augmentation.h"
#include "quadruped_mpo/core/mpo_learner.h"
#include "quadruped_mpo/core/n_step_adder.h"
#include "quadruped_mpo/core/replay_buffer.h"

namespace quadruped_mpo {

// The policy every actor acts with, by the agent's schedule:
// - lockstep: the learner's own, with its acting stream (so a seed reproduces a run);
// - pipelined: a copy of the learner's taken when the agent publishes updates, with the learner's
//   acting stream (checkpointed, and never drawn from by an update, which may run meanwhile), so a
//   seed and a resumed checkpoint reproduce a run too;
// - free-running: the same copy with its own sampling stream, so that acting never waits for an
//   update (not reproducible, and not checkpointed: free-running runs are not reproducible anyway).
class ActingPolicy {
 public:
  ActingPolicy(MpoLearner* learner, LearnerSchedule schedule, std::mt19937_64 rng);

  // The action at observation: sampled with noise's next draw (training) or the mean.
  void act(const Eigen::VectorXf& observation, ExplorationNoise* noise, bool sample, Eigen::VectorXf* action);
  // A copy takes the learner's parameters (and observation normaliser) after an update. No-op in
  // lockstep.
  void refresh();
  // After the learner was loaded: the copy starts from its policy again.
  void reset();
  // E||mu(M_s s) - M_a mu(s)|| of the acting policy over states (columns).
  double mirrorError(const Eigen::MatrixXf& states, const MpoMirror& mirror);

 private:
  MpoLearner* learner_;
  bool lockstep_;
  std::mt19937_64* stream_;  // the copy's draws: the learner's acting stream or rng_
  GaussianPolicy<float> copy_;
  GaussianPolicy<float>::Workspace ws_;
  std::mt19937_64 rng_;
};

// One actor's running episode: actor 0 is the only one in-process and the one that evaluates; the
// learner node's other sims are actors 1.. into the same replay.
class Actor {
 public:
  // action_repeat k >= 1: each action the actor chooses is applied for k environment steps (the
  // control-suite agents' action repeat), and one transition spans them.
  Actor(ReplayBuffer* replay, const NStepConfig& n_step, int action_dim, float correlation, int action_repeat = 1);

  // A first step: a new episode of the given kind at `observation` (cut() the running one first).
  void begin(bool evaluation, double start_upright);
  // A step our last action reached. Its reward and discount join the held action's; after the
  // action's k-th step, or the episode's last, one transition goes into the replay (a training
  // episode): the rewards summed, the discounts multiplied, the observation reached.
  void record(double reward, double discount, bool last, bool truncated);
  // A step another action reached: no transition; a training episode's n-step chain ends at the
  // step before (bootstrapping from it) and starts afresh here unless the episode is over.
  void recordForeign(double reward, bool last);
  // Ends the running episode where it is (its pending steps into the replay as truncated
  // transitions); false when none was running.
  bool cut();
  // The episode reached its last step.
  void finish() { running_ = false; }
  // Whether the step just observed needs a new action: the first of an episode, one after a
  // foreign action, or one after the held action's k-th step. Otherwise action() holds.
  bool decisionDue() const { return held_steps_ == 0; }
  // The next action at observation(), into action().
  void act(ActingPolicy& policy) { policy.act(observation_, &noise_, !evaluation_, &action_); }
  // An evaluation episode keeps the states it visits (the row's mirror error).
  void keepState() {
    if (evaluation_) visited_.insert(visited_.end(), observation_.data(), observation_.data() + observation_.size());
  }

  bool running() const { return running_; }
  bool evaluation() const { return evaluation_; }
  int steps() const { return steps_; }
  double returnSum() const { return return_sum_; }
  double startUpright() const { return start_upright_; }
  // Observations of an evaluation episode, column-major.
  const std::vector<float>& visited() const { return visited_; }
  // The step's observation in float32 (set before begin / record).
  Eigen::VectorXf& observation() { return observation_; }
  const Eigen::VectorXf& observation() const { return observation_; }
  // The action returned by the last act() (or one set from a bag).
  Eigen::VectorXf& action() { return action_; }
  // A bag's action for the next step. One that differs from the held action ends the hold: its
  // steps so far become a shorter transition, so that every transition holds one action.
  void takeAction(const Eigen::VectorXf& taken);

 private:
  // The next step chooses an action afresh (no steps held, no reward or discount gathered).
  void restartHold();
  // A hold cut before its k-th step (a foreign action, an interruption) still goes into the
  // replay, as a shorter transition to the observation its last step reached.
  void flushHold();

  NStepAdder adder_;
  ExplorationNoise noise_;  // its training episodes' exploration, restarted each episode
  int action_repeat_ = 1;
  // The held action so far: steps it was applied, their rewards' sum and their discounts' product.
  int held_steps_ = 0;
  double held_reward_ = 0.0;
  double held_discount_ = 1.0;
  Eigen::VectorXf held_reached_;  // the observation the held action's last step reached
  bool running_ = false;
  bool evaluation_ = false;
  int steps_ = 0;
  double return_sum_ = 0.0;
  double start_upright_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<float> visited_;
  Eigen::VectorXf observation_;
  Eigen::VectorXf action_;
};

}  // namespace quadruped_mpo
