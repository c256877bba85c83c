#include "quadruped_mpo/core/n_step_adder.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace quadruped_mpo {

void NStepConfig::validate() const {
  if (n_step < 1) {
    throw std::invalid_argument("NStepConfig.n_step must be >= 1, got " + std::to_string(n_step));
  }
  if (!(discount >= 0.0 && discount <= 1.0)) {
    throw std::invalid_argument("NStepConfig.discount must be in [0, 1], got " + std::to_string(discount));
  }
}

NStepAdder::NStepAdder(ReplayBuffer* replay, const NStepConfig& config) : replay_(replay), config_(config) {
  if (replay_ == nullptr) {
    throw std::invalid_argument("NStepAdder: replay is null");
  }
  config_.validate();
}

void NStepAdder::observeFirst(const ConstVector& observation) {
  requireFiniteVector(observation, replay_->observationSize(), "NStepAdder::observeFirst: observation");
  // An unfinished episode is cut here, never continued into the new one.
  if (in_episode_) {
    ++interrupted_episodes_;
    flush();
  }
  last_observation_ = observation;
  in_episode_ = true;
}

std::string stepRuleViolation(double reward, double discount, bool last, bool truncated) {
  if (!std::isfinite(reward) || std::abs(reward) > std::numeric_limits<float>::max()) {
    return "reward is " + std::to_string(reward) + " (not a finite float)";
  }
  if (!(discount >= 0.0 && discount <= 1.0)) return "discount is " + std::to_string(discount) + ", outside [0, 1]";
  if (truncated && !last) return "truncated is set on a step that is not last";
  if (truncated && discount == 0.0) return "discount is 0 on a truncated step (a truncation bootstraps)";
  if (discount == 0.0 && !last) return "discount is 0 on a step that is not last (a termination ends the episode)";
  return {};
}

void NStepAdder::add(const ConstVector& action, double reward, double discount, const ConstVector& next_observation,
                     bool last, bool truncated) {
  // Every check before any change, so a refusal loses nothing.
  if (!in_episode_) {
    throw std::logic_error("NStepAdder::add: no episode running (call observeFirst() after a reset)");
  }
  requireFiniteVector(action, replay_->actionSize(), "NStepAdder::add: action");
  requireFiniteVector(next_observation, replay_->observationSize(), "NStepAdder::add: next_observation");
  const std::string violation = stepRuleViolation(reward, discount, last, truncated);
  if (!violation.empty()) throw std::invalid_argument("NStepAdder::add: " + violation);

  // The new step waits for n-1 more; the oldest is complete once n are pending.
  pending_.push_back(Pending{last_observation_, action, reward, discount});
  last_observation_ = next_observation;
  ++steps_;
  if (static_cast<int>(pending_.size()) == config_.n_step) {
    emitOldest();
  }
  // The end of an episode completes every pending step with what is left of it.
  if (last) {
    ++episodes_;
    flush();
  }
}

void NStepAdder::truncateEpisode() {
  if (!in_episode_) return;
  ++interrupted_episodes_;
  flush();
}

void NStepAdder::emitOldest() {
  // R = sum_k gamma^k (prod_{j<k} d_j) r_k over the pending steps; D = prod d_j.
  double ret = 0.0;
  double weight = 1.0;   // gamma^k times the discounts of the steps before k
  double product = 1.0;  // D
  for (const Pending& p : pending_) {
    ret += weight * p.reward;
    weight *= config_.discount * p.discount;
    product *= p.discount;
  }
  const double gamma_n = std::pow(config_.discount, static_cast<double>(pending_.size()));
  const Pending& oldest = pending_.front();
  replay_->add(oldest.observation, oldest.action, static_cast<float>(ret), static_cast<float>(gamma_n * product),
               last_observation_);
  pending_.pop_front();
  ++transitions_;
}

void NStepAdder::flush() {
  while (!pending_.empty()) emitOldest();
  in_episode_ = false;
}

}  // namespace quadruped_mpo
