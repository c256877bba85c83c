// What the actor/learner loop (agent.h) adds to the learner's hyper-parameters: the schedule of
// gradient steps against environment steps, and of evaluation episodes against training ones.
#pragma once

#include <string>

#include "quadruped_mpo/core/mpo_config.h"

namespace quadruped_mpo {

// Who runs the gradient steps.
enum class LearnerSchedule {
  // Agent::observe() runs them, a fixed number per environment step: the in-process runner, and
  // the ROS learner in lockstep with the sim. Same seed, same config: the same learning curve.
  kLockstep,
  // The owner calls Agent::learnerStep() (a learner thread beside a paced sim): observe() only acts
  // and inserts. Not reproducible step for step (thread timing decides the interleaving).
  kFreeRunning,
  // Lockstep's count of gradient steps, run on a worker thread while the environment steps on:
  // at a step where updates are due, observe() samples their batches, hands them to the worker
  // and returns at once with an action of the acting copy, which takes the learner's parameters
  // when the agent next waits for the worker (the next step with updates due, or the episode's
  // end). So the acting policy is one round of updates behind lockstep's, at fixed points of the
  // step stream: the same seed and config give the same curve whatever the threads' timing (not
  // lockstep's curve). Physics, acting and, through ROS, the messages overlap the update.
  kPipelined,
};

// Parses "lockstep", "pipelined" or "free"; throws std::invalid_argument naming the bad value.
LearnerSchedule parseLearnerSchedule(const std::string& name);
const char* toString(LearnerSchedule schedule);

struct AgentConfig {
  MpoConfig mpo;

  // Gradient steps per environment step once the replay holds mpo.min_replay_size transitions,
  // whatever the batch size: the one update-ratio setting. At 1/8 (Acme's 32 samples per insert
  // at batch 256) no walk run righted itself by 1M env steps; at 1/2 five of six did
  // (quadruped_mpo/doc/learning.md). The paper's learner was data-limited (an actor slowed to a
  // few thousand steps per 30 s, the learner free-running); a fixed ratio reproduces that regime
  // deterministically: the learner never sees more data per gradient step than the ratio allows,
  // whatever the machine's speed.
  double learner_steps_per_env_step = 0.5;
  static constexpr double kMaxLearnerStepsPerEnvStep = 1000.0;

  // evaluation_episodes evaluation episodes (mean action, no inserts, no learning) after every
  // evaluation_interval training episodes; interval 0: never. Episodes are told apart by the
  // agent, not by the environment, so one environment (the in-process one or the ROS sim) serves
  // both and the two paths see the same stream of episodes and seeds. Several episodes per
  // evaluation average over the random start orientation (a return is ~0 upside down, ~500 upright).
  // Every evaluation block runs from the same start states, whatever the run's seed or condition
  // (Agent::nextEpisodeSeed): the first evaluation_episodes of one fixed set.
  int evaluation_interval = 20;
  int evaluation_episodes = 20;
  // Where the observation holds torso_upright (the world z of the torso's z axis; 47 in the
  // quadruped's layout, quadruped_sim/observation_layout.h): an evaluation block reports how many
  // of its back starts end upright from it (training_statistics.h). -1: no righting statistics.
  int upright_index = 47;

  LearnerSchedule schedule = LearnerSchedule::kLockstep;

  // The training episodes' exploration noise (exploration_noise.h): 0 white, as Acme's MPO; c in
  // (0, 1) an AR(1) noise whose draws stay correlated for about 1 / (1 - c) steps.
  float exploration_correlation = 0.0f;

  // Environment steps each chosen action is applied for (training and evaluation alike), one
  // transition per action: its rewards summed, mpo.discount and mpo.n_step counted in actions.
  // The control-suite agents of the published quadruped curves (TD-MPC2, MR.Q, DreamerV3, DrQ-v2,
  // SimBa) all act with 2: the actuators low-pass their controls, so a held action moves them
  // further, and the discount reaches twice as far in time. learner_steps_per_env_step stays per
  // environment step. 1: an action per step (Acme's MPO).
  int action_repeat = 1;
  static constexpr int kMaxActionRepeat = 1000;

  // Throws std::invalid_argument naming the first bad field (mpo's included) and its value.
  void validate() const;
};

// A text listing of every field, "name=value" per line (mpo's prefixed "mpo."): logs, and the
// fingerprint an agent checkpoint is checked against.
std::string describe(const AgentConfig& config);

}  // namespace quadruped_mpo
