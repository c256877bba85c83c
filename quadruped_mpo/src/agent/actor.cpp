#include "quadruped_mpo/agent/actor.h"

namespace quadruped_mpo {

ActingPolicy::ActingPolicy(MpoLearner* learner, LearnerSchedule schedule, std::mt19937_64 rng)
    : learner_(learner),
      lockstep_(schedule == LearnerSchedule::kLockstep),
      stream_(schedule == LearnerSchedule::kPipelined ? &learner->actorRng() : &rng_),
      copy_(learner->policy()),
      rng_(rng) {}

void ActingPolicy::act(const Eigen::VectorXf& observation, ExplorationNoise* noise, bool sample,
                       Eigen::VectorXf* action) {
  if (lockstep_) {
    *action = sample ? learner_->act(observation, noise) : learner_->act(observation, false);
    return;
  }
  copy_.forward(ws_, observation);
  *action = ws_.mean.col(0);
  if (sample) *action += ws_.stddev.col(0).cwiseProduct(noise->next(*stream_));
}

void ActingPolicy::refresh() {
  if (lockstep_) return;
  copy_.network().parameters() = learner_->policyParameters();
  // The normaliser the update used (observation_normalization; the identity otherwise).
  copy_.setObservationNormalizer(learner_->policy().observationNormalizer());
}

void ActingPolicy::reset() { copy_ = learner_->policy(); }

double ActingPolicy::mirrorError(const Eigen::MatrixXf& states, const MpoMirror& mirror) {
  if (lockstep_) return learner_->mirrorError(states, mirror);
  return policyMirrorError(copy_, ws_, mirror, states);
}

Actor::Actor(ReplayBuffer* replay, const NStepConfig& n_step, int action_dim, float correlation, int action_repeat)
    : adder_(replay, n_step),
      noise_(action_dim, correlation),
      action_repeat_(action_repeat),
      action_(Eigen::VectorXf::Zero(action_dim)) {}

void Actor::restartHold() {
  held_steps_ = 0;
  held_reward_ = 0.0;
  held_discount_ = 1.0;
}

void Actor::flushHold() {
  if (!evaluation_ && held_steps_ > 0) adder_.add(action_, held_reward_, held_discount_, held_reached_, false, false);
  restartHold();
}

void Actor::begin(bool evaluation, double start_upright) {
  evaluation_ = evaluation;
  if (!evaluation_) adder_.observeFirst(observation_);
  running_ = true;
  steps_ = 0;
  return_sum_ = 0.0;
  start_upright_ = start_upright;
  noise_.restart();
  visited_.clear();
  restartHold();
}

void Actor::record(double reward, double discount, bool last, bool truncated) {
  ++steps_;
  return_sum_ += reward;
  // The held action's steps gather into one transition, as an action-repeat wrapper sums them.
  ++held_steps_;
  held_reward_ += reward;
  held_discount_ *= discount;
  if (held_steps_ < action_repeat_ && !last) {
    if (!evaluation_) held_reached_ = observation_;
    return;
  }
  if (!evaluation_) adder_.add(action_, held_reward_, held_discount_, observation_, last, truncated);
  restartHold();
}

void Actor::recordForeign(double reward, bool last) {
  ++steps_;
  return_sum_ += reward;
  // The held action's steps so far end with it: the next step chooses afresh.
  flushHold();
  if (evaluation_) return;
  adder_.truncateEpisode();
  if (!last) adder_.observeFirst(observation_);
}

void Actor::takeAction(const Eigen::VectorXf& taken) {
  if (held_steps_ > 0 && taken != action_) flushHold();
  action_ = taken;
}

bool Actor::cut() {
  if (!running_) return false;
  flushHold();
  if (!evaluation_) adder_.truncateEpisode();
  running_ = false;
  steps_ = 0;
  return_sum_ = 0.0;
  visited_.clear();
  action_.setZero();
  return true;
}

}  // namespace quadruped_mpo
