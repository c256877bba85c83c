// Turns a stream of environment steps into n-step transitions, episode by episode, written into a
// ReplayBuffer (Acme's NStepTransitionAdder, without the framework).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <deque>
#include <string>

#include "quadruped_mpo/core/replay_buffer.h"

namespace quadruped_mpo {

struct NStepConfig {
  int n_step = 5;         // steps summed before bootstrapping (Acme's MPO default)
  double discount = 0.99; // gamma

  // Throws std::invalid_argument naming the bad field and its value.
  void validate() const;
};

// For each step t it emits (s_t, a_t, R_t, gamma^n' * D, s_{t+n'}) with
//   R_t = sum_{k<n'} gamma^k (prod_{j<=k} d_{t+j}) r_{t+k+1}   (Acme's convention: a reward is
//         weighted by the discounts of the steps before it, not its own),
//   D   = prod_{j<=n'} d_{t+j},
// n' = n, or what is left of the episode at its end. A termination (discount 0) gives D = 0; a
// time-limit truncation keeps its discount (1) and so bootstraps from the final observation.
// The rules of a step after the first, in one place for the adder and the agent that feeds it:
// a finite reward within float range (the replay stores float32), a discount in [0, 1], truncated
// only on a last step and never with discount 0 (a truncation bootstraps), discount 0 only on a
// last step (a termination ends the episode). Empty when they hold, else what is wrong.
std::string stepRuleViolation(double reward, double discount, bool last, bool truncated);

class NStepAdder {
 public:
  // replay must outlive the adder; its sizes are the ones checked here.
  explicit NStepAdder(ReplayBuffer* replay, const NStepConfig& config = NStepConfig());

  // Starts an episode at observation s_0. If the previous episode had not ended (the sim restarted),
  // it is first ended as by truncateEpisode(): its pending steps become shorter transitions that
  // bootstrap from the last observation seen, so nothing is lost and no transition ever joins two
  // episodes (the steps seen are a correct n'-step return; the cut is external, not a termination).
  // Throws std::invalid_argument naming the observation for a wrong size or a non-finite entry.
  void observeFirst(const ConstVector& observation);

  // One environment step: action a_t taken at the last observation, then reward r_{t+1}, discount
  // d_{t+1} in [0, 1] and observation s_{t+1}; last ends the episode, truncated says it ended by the
  // time limit. Throws std::invalid_argument naming the field for a wrong size, a non-finite value,
  // a discount outside [0, 1], truncated without last, a truncation with discount 0 (a truncation
  // bootstraps), or discount 0 without last (a termination ends the episode); std::logic_error when
  // no episode is running (no observeFirst() since the last end). Nothing changes on a refusal.
  void add(const ConstVector& action, double reward, double discount, const ConstVector& next_observation, bool last,
           bool truncated);

  // Ends the running episode here without a termination: the pending steps are flushed as shorter
  // transitions bootstrapping from the last observation (for a lost message or a shutdown). No-op
  // when no episode runs.
  void truncateEpisode();

  bool inEpisode() const { return in_episode_; }
  // Steps passed to add(), transitions written, episodes ended by a last step, episodes cut short
  // (by observeFirst() or truncateEpisode() before their last step).
  int64_t steps() const { return steps_; }
  int64_t transitions() const { return transitions_; }
  int64_t episodes() const { return episodes_; }
  int64_t interruptedEpisodes() const { return interrupted_episodes_; }
  const NStepConfig& config() const { return config_; }

 private:
  // A step still waiting for its n-step return: s_t, a_t, r_{t+1}, d_{t+1}.
  struct Pending {
    Eigen::VectorXf observation;
    Eigen::VectorXf action;
    double reward;
    double discount;
  };

  // Writes the transition of the oldest pending step, over every pending step, and drops it.
  void emitOldest();
  // Emits every pending step (shorter and shorter transitions) and ends the episode.
  void flush();

  ReplayBuffer* replay_;
  NStepConfig config_;
  std::deque<Pending> pending_;
  Eigen::VectorXf last_observation_;  // s of the latest step: the state every pending step bootstraps from
  bool in_episode_ = false;
  int64_t steps_ = 0;
  int64_t transitions_ = 0;
  int64_t episodes_ = 0;
  int64_t interrupted_episodes_ = 0;
};

}  // namespace quadruped_mpo
