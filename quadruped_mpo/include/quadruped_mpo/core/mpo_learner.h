// The MPO learner: online and target policy and critic, their Adam states, the duals, and one
// gradient step per update(batch), with the ways of teaching it the mirror as options, one at a
// time: the paper's mirrored data (MpoConfig::augmentation, mirror_augmentation.h), a mirror
// penalty on the policy mean (mirror_loss, mirror_loss.h), networks symmetric by construction
// (equivariant, equivariant_networks.h). ROS-free; not thread-safe (one thread calls act and update, or
// the caller locks). update() spreads its work over Eigen::nbThreads() threads (OpenMP; set it
// with Eigen::setNbThreads) with the same results for any count.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "quadruped_mpo/core/exploration_noise.h"
#include "quadruped_mpo/core/adam.h"
#include "quadruped_mpo/core/critic.h"
#include "quadruped_mpo/core/gaussian_policy.h"
#include "quadruped_mpo/core/mirror_augmentation.h"
#include "quadruped_mpo/core/mirror_loss.h"
#include "quadruped_mpo/core/mpo_config.h"
#include "quadruped_mpo/core/transition_batch.h"

namespace quadruped_mpo {

// What one update measured (before its parameter change), and the learner's counters after it.
struct MpoStatistics {
  std::int64_t steps = 0;            // updates applied so far
  std::int64_t skipped_updates = 0;  // updates refused so far for a non-finite loss or gradient
  bool skipped = false;              // this update was refused: parameters, optimisers and duals kept
  bool reset = false;                // the last layers were reset after this step (MpoConfig::reset_period)
  // mean 0.5 (y - Q(s, a))^2 (over the augmented batch when on); a categorical critic's
  // (critic_atoms >= 2) cross-entropy -mean sum_k target_k log p_k(s, a) to the projected target.
  // Unweighted: a prioritised batch's importance weights scale the gradient only.
  float critic_loss = 0;
  float policy_loss = 0;             // -mean_j sum_i w_ij [log pi_mu + log pi_sigma]
  float kl_loss = 0;                 // sum_d alpha_d KL_d, mean and stddev parts together
  float kl_mean = 0;                 // KL(pi_target || pi_mu), mean over action dimensions
  float kl_stddev = 0;               // KL(pi_target || pi_sigma), mean over action dimensions
  float kl_e_step = 0;               // mean_j sum_i w_ij log(N w_ij): E-step weights against uniform
  float penalty_kl = 0;              // the same for the action-penalisation weights
  float temperature = 0;             // eta
  float penalty_temperature = 0;     // the action penalisation's eta
  float alpha_mean = 0;              // mean over dimensions
  float alpha_stddev = 0;            // mean over dimensions
  float q_mean = 0;                  // mean online Q(s_t, a_t) over the critic batch (categorical: expected)
  float mean_target = 0;             // mean TD target y
  float mean_policy_stddev = 0;      // mean online stddev at s'
  float critic_gradient_norm = 0;    // before clipping
  float policy_gradient_norm = 0;    // before clipping
  float mirror_loss = 0;             // the mirror_loss condition's penalty (0 in the others)
  // E_j || mu(M_s s'_j) - M_a mu(s'_j) || before the update, over the batch's first 64 next states;
  // NaN when the learner has no mirror.
  float policy_mirror_error = 0;
};

// Wall seconds an update spent in each of its phases, summed over the updates since the last
// MpoLearner::resetPhaseTimes() (benchmarks; a checkpoint does not keep them). On two threads the
// critic fit and the policy improvement run side by side: each is its own thread's time.
struct UpdatePhaseTimes {
  double target_policy = 0;       // the target policy's mean and stddev at s' (and M_s s')
  double sample_actions = 0;      // N actions per state from it
  double target_critic = 0;       // the E-step's Q_target on batch x N actions, and the TD targets
  double critic_fit = 0;          // the critic's forward, loss and backward (the mirrored batch too)
  double policy_improvement = 0;  // E-step weights, M-step forward and backward, dual gradients
  double mirror_error = 0;        // of which: the policy_mirror_error statistic
  double adam = 0;                // the three Adam steps
  std::int64_t updates = 0;
};

class MpoLearner {
 public:
  // Validates config (std::invalid_argument naming the field). A mirror is required by every
  // condition but the normal one (augmentation, mirror_loss, equivariant); given in the normal one,
  // it only feeds policy_mirror_error.
  explicit MpoLearner(const MpoConfig& config, std::optional<MpoMirror> mirror = std::nullopt);

  // The action for one observation: a sample of the online policy (from the acting random
  // stream, separate from the learner's) or its mean. Not clipped: the environment clips, the
  // critic clips its input. Throws std::invalid_argument for a wrong size or a non-finite entry.
  Eigen::VectorXf act(const Eigen::Ref<const Eigen::VectorXf>& observation, bool sample);
  // A sample mean + stddev * noise.next(acting stream): for white noise the same as act(., true).
  Eigen::VectorXf act(const Eigen::Ref<const Eigen::VectorXf>& observation, ExplorationNoise* noise);
  // The acting stream act() draws from: part of the checkpoint, never drawn from by update(), so
  // that a copy of the policy may act with it while an update runs on another thread.
  std::mt19937_64& actorRng() { return state_.actor_rng; }

  // One gradient step on batch (any size >= 1). Throws std::invalid_argument naming the field
  // and entry for wrong sizes, non-finite values or a discount outside [0, 1]; nothing changes
  // then. A non-finite loss or gradient skips the step (see MpoStatistics::skipped). A batch with
  // weights (prioritised replay) scales each column's critic gradient by its weight (> 0).
  MpoStatistics update(const TransitionBatch& batch);
  // The last update's TD errors y_j - Q(s_j, a_j) of the batch's own columns (not the mirrored
  // copies), before its step; a categorical critic's in expected values. The priorities of a
  // prioritised replay.
  const Eigen::VectorXf& tdErrors() const { return ws_.td_errors; }

  // observation_normalization: the normaliser of all four networks (online and target policy and
  // critic) from the moments of the replay's observations, set before every update. In a mirrored
  // condition the moments are symmetrised first, so that the mirrored data it trains on is
  // normalised alike and the equivariant networks stay exactly equivariant. Throws
  // std::logic_error when the option is off (a default learner never normalises).
  void setObservationMoments(const ObservationMoments& moments);
  const ObservationNormalizer& observationNormalizer() const { return state_.policy.observationNormalizer(); }

  // Checkpoint: networks, targets, Adam states, duals, counters and both random streams, in a
  // versioned binary file with a CRC-32, written atomically. load() throws std::runtime_error
  // naming the file and the problem (missing, truncated, corrupt, another version, another
  // config) and then leaves the learner as it was.
  void save(const std::string& path) const;
  void load(const std::string& path);

  // E_j || mu(M_s s_j) - M_a mu(s_j) || of the online policy over the columns of observations.
  float mirrorError(const Eigen::MatrixXf& observations, const MpoMirror& mirror) const;

  const MpoConfig& config() const { return config_; }
  const UpdatePhaseTimes& phaseTimes() const { return phase_times_; }
  void resetPhaseTimes() { phase_times_ = UpdatePhaseTimes(); }
  const MirrorAugmentation& augmentation() const { return augmentation_; }
  const MirrorLoss& mirrorLoss() const { return mirror_loss_; }
  std::int64_t steps() const { return state_.steps; }
  std::int64_t skippedUpdates() const { return state_.skipped_updates; }
  const GaussianPolicy<float>& policy() const { return state_.policy; }
  const GaussianPolicy<float>& targetPolicy() const { return state_.target_policy; }
  const Critic<float>& critic() const { return state_.critic; }
  const Critic<float>& targetCritic() const { return state_.target_critic; }
  // The online policy's and critic's Adam states (laid out like their network's parameters).
  const AdamState& policyAdam() const { return state_.policy_adam; }
  const AdamState& criticAdam() const { return state_.critic_adam; }
  // Raw (pre-softplus) duals: temperature, penalty temperature, alpha_mean (A), alpha_stddev (A).
  const Eigen::VectorXf& rawDuals() const { return state_.duals; }
  // The online policy's flat parameters, e.g. for an actor process (GaussianPolicy layout).
  const Eigen::VectorXf& policyParameters() const { return state_.policy.network().parameters(); }

 private:
  // Everything a checkpoint holds; replaced as a whole by load().
  struct State {
    GaussianPolicy<float> policy, target_policy;
    Critic<float> critic, target_critic;
    AdamState policy_adam, critic_adam, dual_adam;
    Eigen::VectorXf duals;
    std::int64_t steps = 0;
    std::int64_t skipped_updates = 0;
    std::mt19937_64 learner_rng;
    std::mt19937_64 actor_rng;
  };

  // Preallocated buffers of one update (contents meaningless between calls).
  struct Workspace {
    Eigen::MatrixXf policy_states, noise, sampled_actions, q_samples, penalty_costs, penalty_weights;
    Eigen::MatrixXf weights, policy_actions, policy_weights, critic_observations, critic_actions;
    Eigen::MatrixXf grad_q, grad_mean, grad_stddev, target_mean, target_stddev;
    // Categorical critic: the sampled actions' mean distribution at s' (atoms x B), its projected
    // n-step target, and that target for the critic batch (repeated for the mirrored copies).
    Eigen::MatrixXf next_distribution, target_distribution, critic_target_distribution;
    Eigen::VectorXf targets, critic_targets, policy_gradient, critic_gradient, dual_gradient, td_errors;
    GaussianPolicy<float>::Workspace policy, act, mirror;
    MirrorLoss::Workspace<float> mirror_loss;
    Critic<float>::Workspace critic;
    std::vector<GaussianPolicy<float>::Workspace> target_policy;  // one per thread
    std::vector<Critic<float>::Workspace> target_critic;          // one per thread
  };

  void validateBatch(const TransitionBatch& batch) const;
  // The same normaliser into all four networks of s (the learner's state, or one being loaded).
  static void setObservationNormalizer(State& s, const ObservationNormalizer& normalizer);
  // Policy evaluation: critic loss and clipped gradient into ws_ and stats.
  void fitCritic(const TransitionBatch& batch, MpoStatistics& stats);
  // E-step, M-step and dual gradients into ws_ and stats; false if a temperature loss is not finite.
  bool improvePolicy(const TransitionBatch& batch, MpoStatistics& stats);
  // Threads of one update: Eigen::nbThreads(). Every product of an update runs inside a parallel
  // region of that many threads, where Eigen's products stay on one thread each: the work is
  // split by the learner only, and the results are the same for any thread count.
  int threads() const;
  // The target policy's mean and stddev at ws_.policy_states, in chunks of states over threads.
  void evaluateTargetPolicy();
  // Q_target(s'_j, a_ij) into ws_.q_samples (N x B), in chunks of states spread over threads; a
  // categorical critic's expected values, and the mean of the N distributions into ws_.next_distribution.
  void evaluateTargetCritic(const Eigen::MatrixXf& next_observation);
  std::string serialize() const;
  State deserialize(const std::string& bytes, const std::string& path) const;

  MpoConfig config_;
  MirrorAugmentation augmentation_;
  MirrorLoss mirror_loss_;
  State state_;
  mutable Workspace ws_;
  UpdatePhaseTimes phase_times_;
};

}  // namespace quadruped_mpo
